// An input's health: how often it arrives and how long since it last did. No ROS.
#pragma once

#include <cstdint>
#include <deque>

namespace vs_nav_common {

class InputStats {
 public:
  /// `window`: s over which the rate is measured.
  explicit InputStats(double window = 2.0) : window_(window) {}

  /// One message arrived at `t` (s, any clock that does not go back).
  void arrived(double t);

  /// Messages per second over the last window before `now` (0 when none).
  double rate(double now) const;
  /// s since the last message (negative when none ever came).
  double age(double now) const;
  std::uint64_t count() const { return count_; }

 private:
  double window_;
  std::deque<double> recent_;  ///< arrival times within the window of the newest
  std::uint64_t count_ = 0;
};

}  // namespace vs_nav_common
