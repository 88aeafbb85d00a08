// One obstacle avoided at a time (thesis §2.4.2.1), as a task with a beginning and an end:
// when it begins (a collision predicted for the goal-driven controller), which obstacle it
// follows and which way round, the blend (2.12)-(2.14), and when it ends — the escape
// (2.15) or the virtual line (§3.5.5.3), and the goal-driven motion predicted clear of the
// obstacle being passed long enough to leave it behind. The obstacle is remembered as all
// of it the episode saw: once a scan splits it (a bay seen close), the spline round the
// hull of its points is followed, and from inside that hull model-free steps lead out.
// Obstacles passed lately are remembered: an avoidance that starts again on one goes round
// the same side. No ROS.
#pragma once

#include <algorithm>
#include <functional>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "vs_nav_control/avoidance.h"
#include "vs_nav_control/model_free.h"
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
  /// s: ... and clear of the obstacle being passed (every point seen of it during the
  /// episode) over this long a roll-out: long enough to leave it behind. The goal-driven
  /// motion out of view is the re-acquisition turn and the approach that follow
  double end_horizon = 12.0;
  /// s: an avoidance that begins this soon after one ended, on the same obstacle, goes
  /// round it the same way (the side is not chosen afresh)
  double side_memory = 20.0;
  /// m: two models are of the same obstacle when a point of one is this close to a point of
  /// the other
  double same_obstacle_gate = 0.15;
  /// m: an obstacle one goes round is at most this long (its points' bounding box): only
  /// then are the parts a scan splits it into one obstacle, its hull followed, its spline a
  /// barrier to roll-outs and the end held until the approach leaves it behind. The walls of
  /// a room meet in corners too, and are not gone round
  double max_hull_extent = 4.0;
  /// s of each dynamic-window sample's roll-out when the robot stands inside the concave
  /// part of the obstacle avoided (the convex model gives no way round): model-free steps
  /// towards its opening until outside (speed, turn rate: the avoidance's; clearance:
  /// robot_radius + margin)
  double model_free_horizon = 2.0;
  double handover_time = 1.0;  ///< s over which λ falls from its value at the end to 0
  double max_speed = 0.5;      ///< m/s: no goal-driven command is faster (bounds the points the prediction looks at)
};

std::string validate(const SupervisorParams& p);

/// m: how far from the robot the supervisor's roll-outs can reach (the end's check looks
/// twice the horizon ahead), beyond which no point needs checking
inline double predictionReach(const SupervisorParams& p) {
  return std::max(2 * p.horizon, p.end_horizon) * p.max_speed + p.avoidance.d_plus + p.robot_radius;
}

/// m: two obstacles closer than this leave no passage for the robot (its disc with the
/// prediction's margin on both sides), nor for the roll-outs: to the robot they are one
inline double noPassageGap(const SupervisorParams& p) {
  return std::max(p.same_obstacle_gate, 2 * (p.robot_radius + p.margin));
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
  int obstacle_id = -1;    ///< the followed obstacle's identity across episodes (-1: none)
  int obstacle_episodes = 0;  ///< avoidance episodes on that obstacle so far (side_memory apart at most)
  bool side_kept = false;  ///< began this cycle going round the way the last episode on it did
  bool way_reversed = false;  ///< ... or against the robot's heading: that end of it leaves no passage
  bool end_blocked = false;///< the escape holds but the goal-driven motion would meet the obstacle being passed
  bool model_free = false; ///< inside the concave part of the obstacle: a model-free step (`command`) towards its opening
  bool model_free_started = false;  ///< ... since this cycle (`cause` says why)
  vs_nav_obstacles::CollisionPrediction prediction;  ///< of the goal-driven controller
  std::vector<Pose2D> predicted;                     ///< the goal-driven roll-out, odom
};

/// Decides when avoidance begins (a collision predicted for the goal-driven controller),
/// which obstacle it follows and which way round (fixed at the start: the way the robot is
/// heading, or the way the last episode on the same obstacle went if it ended less than
/// `side_memory` ago), blends (2.12) with λ (2.13)/(2.14), and ends it when the escape
/// condition (2.15) — or, with the target out of view, the virtual line of §3.5.5.3 — has
/// held while the goal-driven motion is predicted to stay `end_clearance` clear over twice
/// the horizon and clear of the obstacle being passed over `end_horizon`; λ then falls to
/// 0 over `handover_time`. (Waiting for λ to reach 0 by distance alone, as (2.14) does, can
/// leave the robot circling an obstacle when both controllers turn the same way; ending
/// while the approach still runs into the obstacle a metre on starts the same avoidance
/// again, and again.)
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
  /// Ends the running avoidance (another behaviour took over); the obstacle is remembered
  /// as passed.
  void reset() {
    if (active_) remember();
    active_ = false;
    escape_latched_ = false;
    handover_ = 0.0;
  }
  /// the obstacle avoided: as remembered (its hull) once there is one
  const ObstacleModel& followed() const { return hull_.spline.empty() ? followed_ : hull_; }
  const Pose2D& lineOrigin() const { return line_origin_; }
  int episodes() const { return episodes_; }
  /// The most episodes any one obstacle needed (a livelock that ends is still one).
  int maxEpisodesOnOneObstacle() const { return max_same_; }
  const SupervisorParams& params() const { return p_; }

 private:
  /// Index of the obstacle in `obstacles` that continues the followed one, or -1.
  int reidentify(const std::vector<ObstacleModel>& obstacles) const;
  /// The followed obstacle (its points of the whole episode) into the passed ones.
  void remember();
  /// Adds a model's points to the episode's, thinned to one per cell.
  void accumulate(const ObstacleModel& m);
  void setEpisodePoints(const vs_nav_obstacles::Points& pts);
  /// Some point of `pts` (every other one) is within `gate` m of the episode's.
  bool nearEpisode(const vs_nav_obstacles::Points& pts, double gate) const;
  static long long cellKey(long long cx, long long cy);
  static long long cellOf(const Vec2& q);
  /// the model whose spline passes nearest `q`, within reid_gate; -1 when none
  int nearestModel(const std::vector<ObstacleModel>& obstacles, const Vec2& q) const;
  /// The followed obstacle as remembered: a spline round the convex hull of every point of
  /// it seen in the episode (the convex chain of §2.3.2.2 seen from all sides: a bay stays
  /// bridged however a close scan splits it).
  void rebuildHull();
  /// The remembered hull is followed: a scan of this episode split the obstacle into
  /// several models, and the robot is outside the hull.
  bool hullInUse(const Pose2D& robot) const;
  /// What path following follows: the remembered hull when in use, else this scan's model.
  const ObstacleModel& shape(const Pose2D& robot) const;
  /// `m` is (a part of) the obstacle being passed: some point of it is closer to the
  /// episode's points than the robot can pass between (noPassageGap), and their hull leaves
  /// the robot outside.
  bool partOfFollowed(const ObstacleModel& m, const Pose2D& robot) const;

  struct Passed {
    vs_nav_obstacles::Points points;  ///< odom
    bool clockwise = false;
    double ended = 0.0;               ///< s, the supervisor's clock
    int id = 0, episodes = 0;
  };

  SupervisorParams p_;
  bool active_ = false;
  bool clockwise_ = false;
  ObstacleModel followed_;
  Vec2 last_closest_{0, 0};
  bool escape_latched_ = false;  ///< the escape held while the goal-driven motion was predicted free
  double handover_ = 0.0;        ///< λ still given to the avoidance after the end, decaying
  Pose2D line_origin_;
  int episodes_ = 0;
  double clock_ = 0.0;                  ///< s: the sum of the updates' dt
  vs_nav_obstacles::Points episode_points_;  ///< every point of the followed obstacle seen in this episode, thinned
  std::unordered_set<long long> episode_cells_;  ///< their cells
  vs_nav_obstacles::Box episode_box_;  ///< their bounding box
  bool hull_dirty_ = true;
  ObstacleModel hull_;                  ///< round the convex hull of episode_points_ (spline empty: none)
  vs_nav_obstacles::Points hull_vertices_;
  bool split_ = false;                  ///< a scan of this episode showed the obstacle as several models
  bool model_free_ = false;             ///< stepping out of the concavity
  /// The way out of the concavity the robot stands in: the middle of the hull's longest
  /// edge along which no point was seen (the opening the convex chain bridged); nullopt
  /// when points line the hull all round.
  std::optional<Vec2> openingOfHull() const;
  int id_ = -1, id_episodes_ = 0, next_id_ = 0, max_same_ = 0;
  std::vector<Passed> passed_;
};

}  // namespace vs_nav_control
