// The clock going back: with use_sim_time, a bag looping or a simulator restarted sets ROS
// time back, and every buffer of stamped inputs then holds the future. Each node that keeps
// such buffers asks this once per cycle and starts afresh when the answer is non-zero.
#pragma once

#include <cmath>

namespace vs_nav_common {

class ClockJump {
 public:
  /// s the clock may step back without it counting (a wall clock's NTP slew, jitter)
  explicit ClockJump(double tolerance = 0.5) : tolerance_(tolerance) {}

  /// `now` (s): how far it is behind the latest time seen, when more than the tolerance (the
  /// jump, s > 0; the latest is then `now`), else 0. Non-finite times are ignored.
  double update(double now) {
    if (!std::isfinite(now)) return 0.0;
    double jump = 0.0;
    if (seen_ && now < latest_ - tolerance_) jump = latest_ - now;
    if (!seen_ || now > latest_ || jump > 0.0) latest_ = now;
    seen_ = true;
    return jump;
  }

 private:
  double tolerance_;
  double latest_ = 0.0;
  bool seen_ = false;
};

}  // namespace vs_nav_common
