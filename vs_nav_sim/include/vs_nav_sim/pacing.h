// The simulator's clock against the wall clock: an event at simulated time t is due when as
// much wall time has passed, over the rate factor, as simulated time since the origin. No ROS.
#pragma once

#include <chrono>
#include <cstdint>

namespace vs_nav_sim {

class RealTimePacer {
 public:
  using Clock = std::chrono::steady_clock;
  /// `rate_factor`: simulated seconds per wall second; 0 = as fast as possible.
  explicit RealTimePacer(double rate_factor) : rate_factor_(rate_factor) {}
  /// Simulated time `sim_now` (ns) is wall time `wall_now` from here on (a start, a reset).
  void restart(Clock::time_point wall_now, std::int64_t sim_now) {
    wall_origin_ = wall_now;
    sim_origin_ = sim_now;
  }
  bool paced() const { return rate_factor_ > 0; }
  /// When the event at simulated time `t` (ns) is due (paced only).
  Clock::time_point due(std::int64_t t) const {
    return wall_origin_ + std::chrono::nanoseconds(static_cast<std::int64_t>((t - sim_origin_) / rate_factor_));
  }

 private:
  double rate_factor_;
  Clock::time_point wall_origin_{};
  std::int64_t sim_origin_ = 0;
};

}  // namespace vs_nav_sim
