// Items held back until their release time (faults.h's delay: a message published late),
// released in time order, those due together in the order pushed. No ROS.
#pragma once

#include <deque>
#include <iterator>
#include <utility>
#include <vector>

namespace vs_nav_sim {

template <class T>
class DelayLine {
 public:
  /// Holds `item` until `release` (s).
  void push(double release, T item) {
    auto it = q_.end();
    while (it != q_.begin() && std::prev(it)->first > release) --it;  // stable: after equal times
    q_.insert(it, {release, std::move(item)});
  }
  /// The items due at `now`, removed.
  std::vector<T> due(double now) {
    std::vector<T> out;
    while (!q_.empty() && q_.front().first <= now) {
      out.push_back(std::move(q_.front().second));
      q_.pop_front();
    }
    return out;
  }
  std::size_t size() const { return q_.size(); }
  void clear() { q_.clear(); }

 private:
  std::deque<std::pair<double, T>> q_;
};

}  // namespace vs_nav_sim
