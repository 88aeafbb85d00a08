// The target re-acquisition heading controller of thesis §3.5.4, (3.27)-(3.29): it turns
// the robot to face the poster's mass centre, computed from the estimated corners, until
// the poster is back in view. No ROS.
#pragma once

#include <vector>

#include "vs_nav_control/types.h"

namespace vs_nav_control {

/// (3.28): x_mc, the abscissa of the target's mass centre in the normalized image (0 without corners).
double massCentreX(const std::vector<Vec2>& corners_normalized);

/// (3.28)-(3.29): the target's mass centre in the normalized image and the bearing error
/// Δθ = atan(-x_mc) (positive: the target is to the left).
double targetBearing(const std::vector<Vec2>& corners_normalized);

/// (3.27) in this package's convention (w > 0 turns left): w = λ_h atan(-x_mc).
double reacquisitionOmega(const std::vector<Vec2>& corners_normalized, double lambda_h);

}  // namespace vs_nav_control
