// The last samples of a stream by their stamps (odometry, mostly), and the lookup of a time
// between two of them: what every consumer of poses at a sensor's stamp keeps. Header-only,
// no ROS; the interpolation is the caller's (a Pose2D's, a Pose3's, a message's).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <deque>
#include <iterator>
#include <limits>

namespace vs_nav_common {

/// A value with the time it is for (s).
template <class T>
struct Stamped {
  double stamp = 0.0;
  T value{};
};

/// Samples in stamp order, at most `capacity`, none older than needed to bracket a time
/// `max_age` s before the newest.
template <class T>
class StampedBuffer {
 public:
  explicit StampedBuffer(std::size_t capacity = 200, double max_age = std::numeric_limits<double>::infinity())
      : capacity_(std::max<std::size_t>(capacity, 2)), max_age_(max_age) {}

  /// False, keeping nothing, for a non-finite stamp or one before the newest (the caller
  /// decides whether that is noise or a restart: `clear()` and add again).
  bool add(double stamp, const T& value) {
    if (!std::isfinite(stamp) || (!samples_.empty() && stamp < samples_.back().stamp)) return false;
    samples_.push_back({stamp, value});
    while (samples_.size() > capacity_) samples_.pop_front();
    // the oldest goes when the next one alone still brackets newest - max_age
    while (samples_.size() > 2 && stamp - samples_[1].stamp > max_age_) samples_.pop_front();
    return true;
  }

  /// The samples around t: `before` the newest at or before t, `after` the oldest after it
  /// (either null where there is none).
  struct Around {
    const Stamped<T>* before = nullptr;
    const Stamped<T>* after = nullptr;
  };
  Around around(double t) const {
    const auto it = std::upper_bound(samples_.begin(), samples_.end(), t,
                                     [](double v, const Stamped<T>& s) { return v < s.stamp; });
    Around a;
    if (it != samples_.begin()) a.before = &*std::prev(it);
    if (it != samples_.end()) a.after = &*it;
    return a;
  }

  /// The newest sample's value replaced (a correction of the same instant); non-empty only.
  void replaceNewest(const T& value) { samples_.back().value = value; }

  bool empty() const { return samples_.empty(); }
  std::size_t size() const { return samples_.size(); }
  const Stamped<T>& oldest() const { return samples_.front(); }
  const Stamped<T>& newest() const { return samples_.back(); }
  void clear() { samples_.clear(); }

 private:
  std::size_t capacity_;
  double max_age_;
  std::deque<Stamped<T>> samples_;
};

/// The fraction of the way from a to b that t lies at (0 when they share a stamp).
template <class T>
double fractionBetween(const Stamped<T>& a, const Stamped<T>& b, double t) {
  return b.stamp > a.stamp ? (t - a.stamp) / (b.stamp - a.stamp) : 0.0;
}

}  // namespace vs_nav_common
