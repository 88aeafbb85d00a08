#include "vs_nav_control/odometry_continuity.h"

#include <cmath>
#include <cstdio>

#include "vs_nav_common/unicycle.h"

namespace vs_nav_control {

Pose2D OdometryContinuity::bridge(double stamp, const Pose2D& raw, double v, double w, std::string* what) {
  if (last_raw_) {
    const double dt = std::max(0.0, stamp - last_stamp_);
    const Pose2D predicted = vs_nav_common::unicycleStep(*last_raw_, last_v_, last_w_, dt);
    const Pose2D d = vs_nav_common::between(predicted, raw);
    const bool jumped = std::hypot(d.x, d.y) > p_.jump_distance || std::abs(d.theta) > p_.jump_angle;
    const bool to_zero = std::hypot(raw.x, raw.y) < p_.zero && std::abs(raw.theta) < p_.zero;
    if (jumped && to_zero) {
      // from here on: the raw odometry's origin is where the robot was predicted to be
      correction_ = vs_nav_common::compose(vs_nav_common::compose(correction_, predicted), vs_nav_common::inverse(raw));
      ++resets_;
      if (what) {
        char b[200];
        std::snprintf(b, sizeof b, "odometry reset to zero (it jumped %.2f m, %.0f deg): bridged, the goal and the "
                      "obstacles kept", std::hypot(d.x, d.y), std::abs(d.theta) * 180 / M_PI);
        *what = b;
      }
    } else if (jumped && what) {
      char b[200];
      std::snprintf(b, sizeof b, "odometry jumped %.2f m, %.0f deg in %.2f s (motion it had not reported): kept",
                    std::hypot(d.x, d.y), std::abs(d.theta) * 180 / M_PI, dt);
      *what = b;
    }
  }
  last_raw_ = raw;
  last_stamp_ = stamp;
  last_v_ = v;
  last_w_ = w;
  return vs_nav_common::compose(correction_, raw);
}

}  // namespace vs_nav_control
