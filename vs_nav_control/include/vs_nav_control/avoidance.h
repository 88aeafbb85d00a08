// Collision avoidance (thesis §2.4): path following (2.11) on the envelope ξ0 of an
// obstacle's B-spline with the errors (2.10), the potential-field variant (2.16)-(2.19),
// blending with the goal-driven controller (2.12) by direct (2.13) or smooth (2.14)
// switching, the escape condition (2.15), and the virtual straight line of §3.5.5.3 for
// deciding the escape while the target is lost. No ROS.
#pragma once

#include <string>

#include "vs_nav_control/types.h"
#include "vs_nav_obstacles/bspline.h"

namespace vs_nav_control {

enum class AvoidanceMethod { kPathFollowing, kPotentialField };
enum class Switching { kDirect, kSmooth };

struct AvoidanceParams {
  AvoidanceMethod method = AvoidanceMethod::kPathFollowing;
  Switching switching = Switching::kSmooth;
  double d0 = 0.5;        ///< m: the envelope ξ0 followed around an obstacle (robot radius + margin)
  double d_plus = 1.0;    ///< m: ξ+, the danger zone's edge (> d0)
  double d_e = 0.3;       ///< m: after the escape the smooth ramp (2.14) runs from d_e to d_plus (0 < d_e < d_plus; d_e < d0 makes λ step down at the escape)
  double k = 4.0;         ///< 1/m: the gain of (2.11) (its slow mode converges at k/(1+2k) < 0.5 per metre)
  double v = 0.2;         ///< m/s: linear velocity while avoiding
  double w_max = 1.0;     ///< rad/s
  double k_virtual = 0.5; ///< 1/m: the gain of the virtual straight-line controller (§3.5.5.3), (2.11) with χ = 0
  /// m: direct switching (2.13) hands over to avoidance below this distance. The thesis
  /// switches at d0, where a unicycle heading at the obstacle still needs its turning
  /// radius v / w_max to turn onto ξ0; ≤ 0 means d0 + v / w_max.
  double d_switch = 0.0;
  // potential field (2.16)-(2.19)
  double k1 = 0.02;       ///< m²: (2.16)-(2.17)
  double k2 = 1.0;        ///< 1/m: (2.16)-(2.17)
  double kv = 0.5;        ///< m/s per unit force: (2.19)
  double kw = 2.0;        ///< rad/s · m per unit force: (2.19)
  double Dx = 0.5;        ///< m: (2.19)
};

std::string validate(const AvoidanceParams& p);

/// The errors (2.10) of a robot (pose in the frame of the spline) with respect to ξ0, for a
/// direction of travel along the curve fixed when the avoidance began (+1: increasing t).
struct EnvelopeErrors {
  double delta_obs = 0;  ///< signed distance to the obstacle curve in the Frenet frame (+: left of the travel)
  double delta = 0;      ///< δ = δ_obs - d0 (2.10a), d0 taken on the robot's side
  double alpha = 0;      ///< α = α_obs (2.10b)
  double chi = 0;        ///< χ on ξ0 (2.10c)
  double chi_obs = 0;
  Vec2 closest{0, 0};    ///< closest point on the obstacle curve
  bool clockwise = false;  ///< the robot goes round the obstacle clockwise (obstacle on its right)
};
EnvelopeErrors envelopeErrors(const vs_nav_obstacles::BSpline& spline, const Pose2D& robot, int direction, double d0);

/// The direction of travel along a curve that agrees with the robot's heading.
int travelDirection(const vs_nav_obstacles::BSpline& spline, const Pose2D& robot);

/// (2.11): w = -v (k δ + α + 2 k sin α - χ cos α).
double pathFollowingOmega(double v, double delta, double alpha, double chi, double k);

/// The avoidance command q̇_co: path following on ξ0, or the potential field.
Command avoidanceCommand(const EnvelopeErrors& e, const AvoidanceParams& p);

/// (2.13) direct or (2.14) smooth switching weight λ in [0, 1] for |δ_obs|.
double blendingWeight(double delta_obs_abs, bool escape, const AvoidanceParams& p);

/// (2.12): (1 - λ) q̇_go + λ q̇_co.
Command blend(const Command& go, const Command& co, double lambda);

/// (2.15): the goal-driven command no longer pushes towards the obstacle.
bool escapeCondition(double w_go, double w_co, bool clockwise);

/// §3.5.5.3: the virtual controller following the straight line from where the avoidance
/// began towards the target (origin and heading in odom), for the robot at `robot` (odom).
double virtualLineOmega(const Pose2D& line_origin, const Pose2D& robot, double v, double k);

/// §3.5.5.3: while the target is lost, avoidance may end when the avoidance controller turns
/// the same way as the virtual one, and harder.
bool virtualEscape(double w_co, double w_virtual);

/// The potential-field force (2.17) and direction (2.18).
double repulsiveForce(double delta_obs, const AvoidanceParams& p);
double forceDirection(double alpha, double delta_obs, double d0, bool clockwise);

}  // namespace vs_nav_control
