// An odometry reset to zero mid-goal (a base driver restarted, its odometry re-initialised)
// bridged: the navigator keeps its goal, obstacles and laser memory in odom, so from the
// reset on every pose is re-expressed to go on from where the last pose and twist put the
// robot, and the reset is reported once. A jump elsewhere than to zero is motion the
// odometry had not reported (a frozen odometry catching up): it is kept, and reported. No ROS.
#pragma once

#include <optional>
#include <string>

#include "vs_nav_control/types.h"

namespace vs_nav_control {

struct OdometryContinuityParams {
  double jump_distance = 0.3;  ///< m: a pose this far from where the last one's twist predicts is a jump
  double jump_angle = 0.35;    ///< rad: ... or this far in heading
  double zero = 0.02;          ///< m and rad: a jump to within this of (0, 0, 0) is a reset
};

class OdometryContinuity {
 public:
  explicit OdometryContinuity(const OdometryContinuityParams& p = {}) : p_(p) {}
  /// The sample the navigator is to use for `raw` (finite, stamps increasing); `what`
  /// (when not null) says what happened when it jumped, else is left as it is.
  Pose2D bridge(double stamp, const Pose2D& raw, double v, double w, std::string* what);
  int resets() const { return resets_; }

 private:
  OdometryContinuityParams p_;
  std::optional<Pose2D> last_raw_;
  double last_stamp_ = 0.0, last_v_ = 0.0, last_w_ = 0.0;
  Pose2D correction_{0, 0, 0};  ///< used = correction ∘ raw
  int resets_ = 0;
};

}  // namespace vs_nav_control
