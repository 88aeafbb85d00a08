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

// ---- one obstacle avoided at a time (§2.4.2.1), as a task with a beginning and an end ----

#include <functional>
#include <vector>

#include "vs_nav_obstacles/collision.h"

namespace vs_nav_control {

/// An obstacle in the odometry frame: its spline ξ_obs and the laser points it came from.
struct ObstacleModel {
  vs_nav_obstacles::BSpline spline;
  vs_nav_obstacles::Points points;
};

/// The goal-driven command the robot would receive at a predicted pose (odom) t s ahead:
/// collision prediction rolls out the controller that will actually be used.
using GoalPredictor = std::function<Command(const Pose2D& pose, double t)>;

struct SupervisorParams {
  AvoidanceParams avoidance;
  double robot_radius = 0.25;  ///< m
  double margin = 0.05;        ///< m: prediction clearance = robot_radius + margin
  double horizon = 3.0;        ///< s of goal-driven motion predicted
  double dt = 0.2;             ///< s between predicted poses
  double reid_gate = 0.4;      ///< m: the followed obstacle is the one whose spline passes this close to its last closest point
  double switch_margin = 0.15; ///< m: another obstacle this much closer than the followed one takes over
  /// m: avoidance ends once the escape holds and the goal-driven motion is predicted (over
  /// twice the horizon) to keep the robot's centre this far from every obstacle, or as far
  /// as it already is if that is less (≤ 0: d0)
  double end_clearance = 0.0;
  double handover_time = 1.0;  ///< s over which λ falls from its value at the end to 0
  double max_speed = 0.5;      ///< m/s: no goal-driven command is faster (bounds the points the prediction looks at)
};

std::string validate(const SupervisorParams& p);

/// m: how far from the robot the supervisor's roll-outs can reach (the end's check looks
/// twice the horizon ahead), beyond which no point needs checking
inline double predictionReach(const SupervisorParams& p) {
  return 2 * p.horizon * p.max_speed + p.avoidance.d_plus + p.robot_radius;
}

/// The points of `items` (each's point given by `pointOf`) within `reach` of `at` that `keep`
/// accepts: what a roll-out about `at` can hit. Collision checks iterate only these.
template <class Items, class PointOf, class Keep>
vs_nav_obstacles::Points pointsWithin(const Items& items, const Vec2& at, double reach, PointOf pointOf, Keep keep) {
  vs_nav_obstacles::Points near;
  for (const auto& item : items) {
    const Vec2& q = pointOf(item);
    if ((q - at).squaredNorm() < reach * reach && keep(item)) near.push_back(q);
  }
  return near;
}

inline vs_nav_obstacles::Points pointsWithin(const vs_nav_obstacles::Points& pts, const Vec2& at, double reach) {
  return pointsWithin(pts, at, reach, [](const Vec2& q) -> const Vec2& { return q; }, [](const Vec2&) { return true; });
}

struct SupervisorOutput {
  bool active = false;     ///< avoidance is running (this cycle's command is the blend)
  bool started = false;    ///< began this cycle
  bool ended = false;      ///< ended this cycle (the command is the goal-driven one)
  bool handed_over = false;///< the escape held but another obstacle blocks the way: its avoidance began this cycle
  std::string cause;       ///< of a start or an end
  Command command;         ///< what to apply (q̇_go when not active)
  Command go, co;
  double lambda = 0.0;
  bool escape = false;
  bool clockwise = false;
  bool virtual_used = false;  ///< the escape was decided by the virtual line (target not visible)
  double w_virtual = 0.0;
  EnvelopeErrors errors;
  int obstacle = -1;       ///< index in this cycle's obstacles of the followed one (-1: remembered model)
  vs_nav_obstacles::CollisionPrediction prediction;  ///< of the goal-driven controller
  std::vector<Pose2D> predicted;                     ///< the goal-driven roll-out, odom
};

/// Decides when avoidance begins (a collision predicted for the goal-driven controller),
/// which obstacle it follows and which way round (fixed at the start: the way the robot is
/// heading), blends (2.12) with λ (2.13)/(2.14), and ends it when the escape condition
/// (2.15) — or, with the target out of view, the virtual line of §3.5.5.3 — has held while
/// the goal-driven motion is predicted to stay `end_clearance` clear; λ then falls to 0
/// over `handover_time`. (Waiting for λ to reach 0 by distance alone, as (2.14) does, can
/// leave the robot circling an obstacle when both controllers turn the same way.)
class AvoidanceSupervisor {
 public:
  explicit AvoidanceSupervisor(const SupervisorParams& p);

  /// `obstacles`: this scan's models in odom (may be empty); `robot`: the pose in odom;
  /// `go`: the goal-driven command now; `predict`: that controller at predicted poses;
  /// `target_visible`: the goal-driven command comes from a seen target (else the
  /// virtual line decides the escape); `target_bearing`: odom heading of the target, for
  /// the virtual line (used when an avoidance starts).
  /// `dt`: s since the last update (the hand-over's clock). `remembered`: points seen
  /// earlier (behind the laser's view now): a predicted hit on them holds the end of an
  /// avoidance, but starts none (they have no model).
  SupervisorOutput update(const std::vector<ObstacleModel>& obstacles, const Pose2D& robot, const Command& go,
                          const GoalPredictor& predict, bool target_visible, double target_bearing, double dt = 0.1,
                          const vs_nav_obstacles::Points* remembered = nullptr);

  bool active() const { return active_; }
  void reset() {
    active_ = false;
    escape_latched_ = false;
    handover_ = 0.0;
  }
  const ObstacleModel& followed() const { return followed_; }
  const Pose2D& lineOrigin() const { return line_origin_; }
  int episodes() const { return episodes_; }
  const SupervisorParams& params() const { return p_; }

 private:
  /// Index of the obstacle in `obstacles` that continues the followed one, or -1.
  int reidentify(const std::vector<ObstacleModel>& obstacles) const;

  SupervisorParams p_;
  bool active_ = false;
  bool clockwise_ = false;
  ObstacleModel followed_;
  Vec2 last_closest_{0, 0};
  bool escape_latched_ = false;  ///< the escape held while the goal-driven motion was predicted free
  double handover_ = 0.0;        ///< λ still given to the avoidance after the end, decaying
  Pose2D line_origin_;
  int episodes_ = 0;
};

}  // namespace vs_nav_control
