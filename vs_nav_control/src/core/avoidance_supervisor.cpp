#include "vs_nav_control/avoidance_supervisor.h"

#include "vs_nav_obstacles/chains.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vs_nav_control {

std::string validate(const SupervisorParams& p) {
  std::ostringstream os;
  os << validate(p.avoidance);
  if (!(p.robot_radius > 0)) os << "robot_radius must be > 0 m; ";
  if (!(p.margin >= 0)) os << "margin must be >= 0 m; ";
  if (!(p.horizon > 0)) os << "horizon must be > 0 s; ";
  if (!(p.dt > 0 && p.dt <= p.horizon)) os << "need 0 < dt <= horizon (s); ";
  if (!(p.reid_gate > 0)) os << "reid_gate must be > 0 m; ";
  if (!(p.switch_margin >= 0)) os << "switch_margin must be >= 0 m; ";
  if (!(p.handover_time > 0)) os << "handover_time must be > 0 s; ";
  if (!(p.max_speed > 0)) os << "max_speed must be > 0 m/s; ";
  if (!(p.end_clearance <= 0 || p.end_clearance > p.robot_radius)) os << "end_clearance must exceed robot_radius (or be <= 0); ";
  if (!(p.end_horizon >= 0 && p.end_horizon <= 120)) os << "end_horizon must be in [0, 120] s; ";
  if (!(p.side_memory >= 0)) os << "side_memory must be >= 0 s; ";
  if (!(p.same_obstacle_gate > 0)) os << "same_obstacle_gate must be > 0 m; ";
  if (!(p.model_free_horizon > 0 && p.model_free_horizon >= p.dt)) os << "model_free_horizon must be > 0 s and >= dt; ";
  if (!(p.max_hull_extent > 0)) os << "max_hull_extent must be > 0 m; ";
  if (!(p.avoidance.d0 > p.robot_radius)) os << "d0 must exceed robot_radius (the envelope would touch the obstacle); ";
  return os.str();
}

AvoidanceSupervisor::AvoidanceSupervisor(const SupervisorParams& p) : p_(p) {
  const auto err = validate(p_);
  if (!err.empty()) throw std::invalid_argument("bad avoidance parameters: " + err);
}

namespace {

constexpr double kEpisodeCell = 0.05;  // m: the episode's points are thinned to one per cell
constexpr double kHullKnotSpacing = 0.3;  // m between the hull spline's knots (as navigationExtractorParams)

/// What a roll-out must not cross of a model: its laser points and, for an obstacle one can
/// go round (at most `max_extent` m across), its spline — the convex chain's bridge across
/// a bay (§2.3.2.2) has no point, and a goal-driven motion that drives between a bay's arms
/// is predicted to hit only its back, once inside it. A room's walls bridged across a
/// corner are no obstacle there.
vs_nav_obstacles::Points barrier(const ObstacleModel& m, double max_extent) {
  vs_nav_obstacles::Points b = m.points;
  if (!m.spline.empty() && vs_nav_obstacles::boundingBox(m.points).diagonal() <= max_extent) {
    const auto s = m.spline.sample(6);
    b.insert(b.end(), s.begin(), s.end());
  }
  return b;
}

/// m: the largest distance between two of the points (a hull's vertices: few)
double extent(const vs_nav_obstacles::Points& v) {
  double d = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t j = i + 1; j < v.size(); ++j) d = std::max(d, (v[i] - v[j]).squaredNorm());
  return std::sqrt(d);
}

bool near(const vs_nav_obstacles::Points& a, const vs_nav_obstacles::Points& b, double gate) {
  if (vs_nav_obstacles::boundingBox(a).apart(vs_nav_obstacles::boundingBox(b), gate)) return false;
  for (std::size_t i = 0; i < a.size(); i += 2)
    for (const auto& q : b)
      if ((a[i] - q).squaredNorm() < gate * gate) return true;
  return false;
}

}  // namespace

long long AvoidanceSupervisor::cellKey(long long cx, long long cy) { return (cx << 32) ^ (cy & 0xffffffffLL); }

long long AvoidanceSupervisor::cellOf(const Vec2& q) {
  return cellKey(static_cast<long long>(std::floor(q.x() / kEpisodeCell)),
                 static_cast<long long>(std::floor(q.y() / kEpisodeCell)));
}

void AvoidanceSupervisor::setEpisodePoints(const vs_nav_obstacles::Points& pts) {
  episode_points_.clear();
  episode_cells_.clear();
  episode_box_ = vs_nav_obstacles::Box{};
  hull_dirty_ = true;
  accumulate(ObstacleModel{vs_nav_obstacles::BSpline{}, pts});
}

void AvoidanceSupervisor::accumulate(const ObstacleModel& m) {
  for (const auto& q : barrier(m, p_.max_hull_extent))
    if (episode_cells_.insert(cellOf(q)).second) {
      episode_points_.push_back(q);
      episode_box_.add(q);
      hull_dirty_ = true;
    }
}

bool AvoidanceSupervisor::nearEpisode(const vs_nav_obstacles::Points& pts, double gate) const {
  if (pts.empty() || episode_points_.empty()) return false;
  if (vs_nav_obstacles::boundingBox(pts).apart(episode_box_, gate)) return false;  // boxes apart: nothing near
  const std::size_t stride = pts.size() > 1 ? 2 : 1;
  const int r = static_cast<int>(std::ceil(gate / kEpisodeCell));
  if ((2 * r + 1) * (2 * r + 1) * (pts.size() / stride) > 4 * episode_points_.size()) {
    // a wide gate: fewer distances than cell look-ups
    vs_nav_obstacles::Box box = vs_nav_obstacles::boundingBox(pts);
    for (const auto& q : episode_points_) {
      if (box.apart(vs_nav_obstacles::boundingBox(vs_nav_obstacles::Points{q}), gate)) continue;
      for (std::size_t i = 0; i < pts.size(); i += stride)
        if ((pts[i] - q).squaredNorm() < gate * gate) return true;
    }
    return false;
  }
  // cells within the gate (Chebyshev): a cell's points are within gate + a cell's diagonal
  for (std::size_t i = 0; i < pts.size(); i += stride) {
    const long long cx = static_cast<long long>(std::floor(pts[i].x() / kEpisodeCell));
    const long long cy = static_cast<long long>(std::floor(pts[i].y() / kEpisodeCell));
    for (int dx = -r; dx <= r; ++dx)
      for (int dy = -r; dy <= r; ++dy)
        if (episode_cells_.count(cellKey(cx + dx, cy + dy))) return true;
  }
  return false;
}

void AvoidanceSupervisor::rebuildHull() {
  if (!hull_dirty_) return;
  hull_dirty_ = false;
  hull_vertices_ = vs_nav_obstacles::convexHull(episode_points_);
  hull_ = ObstacleModel{};
  if (hull_vertices_.size() < 3) return;
  // knots every ~0.3 m along the hull's edges, closed: the spline follows straight faces
  vs_nav_obstacles::Points knots;
  const std::size_t n = hull_vertices_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = hull_vertices_[i];
    const Vec2& b = hull_vertices_[(i + 1) % n];
    // (bounded: garbage coordinates must not allocate without end)
    const int extra = static_cast<int>(std::min(64.0, std::ceil((b - a).norm() / kHullKnotSpacing))) - 1;
    for (int k = 0; k <= std::max(0, extra); ++k) knots.push_back(a + (b - a) * (double(k) / (std::max(0, extra) + 1)));
  }
  knots.push_back(knots.front());
  hull_.spline = vs_nav_obstacles::BSpline::interpolate(knots);
  hull_.points = episode_points_;
}

bool AvoidanceSupervisor::hullInUse(const Pose2D& robot) const {
  // only once a scan has split the obstacle into several models (a bay it no longer
  // bridges): elsewhere the scan's convex chain is the thesis's model
  return split_ && !hull_.spline.empty() && !followed_.spline.empty() && extent(hull_vertices_) <= p_.max_hull_extent &&
         !vs_nav_obstacles::insideConvex(hull_vertices_, Vec2(robot.x, robot.y));
}

const ObstacleModel& AvoidanceSupervisor::shape(const Pose2D& robot) const {
  return hullInUse(robot) ? hull_ : followed_;
}

bool AvoidanceSupervisor::partOfFollowed(const ObstacleModel& m, const Pose2D& robot) const {
  // nor is a wall that meets it: an obstacle is what the robot can go round (cheap first:
  // a hull is at least as long as the box round it is wide or high)
  vs_nav_obstacles::Box box = episode_box_;
  for (const auto& q : m.points) box.add(q);
  if (box.empty() || (box.hi - box.lo).maxCoeff() > p_.max_hull_extent) return false;
  const bool touching = nearEpisode(m.points, p_.same_obstacle_gate);
  if (!touching && !nearEpisode(m.points, noPassageGap(p_))) return false;
  vs_nav_obstacles::Points all = hull_vertices_.empty() ? episode_points_ : hull_vertices_;
  all.insert(all.end(), m.points.begin(), m.points.end());
  const vs_nav_obstacles::Points h = vs_nav_obstacles::convexHull(all);
  if (extent(h) > p_.max_hull_extent) return false;
  // a part the robot stands among is another obstacle (the walls of a corner it is in,
  // their hull holding the robot), unless the gap between them leaves no way through: then
  // the robot stands in the concave part of one obstacle (a funnel's arms), whose way out is
  // the opening. (Away from such a concavity a gap the robot cannot pass joins nothing: a
  // wall seen in pieces beside a box would make a hull round the room's wall.)
  const bool inside = vs_nav_obstacles::insideConvex(h, Vec2(robot.x, robot.y));
  return touching ? !inside : inside;
}

std::optional<Vec2> AvoidanceSupervisor::openingOfHull() const {
  std::optional<Vec2> best;
  double widest = 2 * p_.robot_radius;  // narrower is no way out
  const std::size_t n = hull_vertices_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = hull_vertices_[i];
    const Vec2& b = hull_vertices_[(i + 1) % n];
    const double len = (b - a).norm();
    if (len <= widest) continue;
    // the longest stretch of the edge with no point near it
    const int k = std::max(2, static_cast<int>(std::ceil(len / kEpisodeCell)));
    double run = 0;
    for (int j = 0; j <= k; ++j) {
      const Vec2 q = a + (b - a) * (double(j) / k);
      const bool lined = nearEpisode(vs_nav_obstacles::Points{q}, p_.same_obstacle_gate);
      run = lined ? 0.0 : run + len / k;
      if (run > widest) widest = run, best = q - (b - a) / len * (run / 2);
    }
  }
  return best;
}

void AvoidanceSupervisor::remember() {
  if (id_ < 0) return;
  accumulate(followed_);
  for (auto& p : passed_)
    if (p.id == id_) {
      p = Passed{episode_points_, clockwise_, clock_, id_, id_episodes_};
      return;
    }
  passed_.push_back(Passed{episode_points_, clockwise_, clock_, id_, id_episodes_});
  if (passed_.size() > 16) passed_.erase(passed_.begin());  // the oldest
}

int AvoidanceSupervisor::nearestModel(const std::vector<ObstacleModel>& obstacles, const Vec2& q) const {
  int best = -1;
  double best_d = p_.reid_gate;
  for (std::size_t j = 0; j < obstacles.size(); ++j) {
    if (obstacles[j].spline.empty()) continue;
    const double d = obstacles[j].spline.project(q).distance;
    if (d < best_d) best_d = d, best = static_cast<int>(j);
  }
  return best;
}

int AvoidanceSupervisor::reidentify(const std::vector<ObstacleModel>& obstacles) const {
  return nearestModel(obstacles, last_closest_);
}

SupervisorOutput AvoidanceSupervisor::update(const std::vector<ObstacleModel>& obstacles, const Pose2D& robot,
                                             const Command& go, const GoalPredictor& predict, bool target_visible,
                                             double target_bearing, double dt,
                                             const vs_nav_obstacles::Points* remembered) {
  SupervisorOutput out;
  out.go = go;
  out.command = go;
  clock_ += std::max(0.0, dt);

  // collision prediction (§2.3.1) of the goal-driven controller, all the time
  // only the points the roll-outs can reach (the end's check looks twice as far)
  const double reach = predictionReach(p_);
  const Vec2 at(robot.x, robot.y);
  auto nearOf = [&](const vs_nav_obstacles::Points& pts) { return pointsWithin(pts, at, reach); };
  std::vector<vs_nav_obstacles::Points> sets;  // index i: obstacles[i]
  sets.reserve(obstacles.size() + 2);
  for (const auto& o : obstacles) sets.push_back(nearOf(barrier(o, p_.max_hull_extent)));
  if (active_) sets.push_back(nearOf(barrier(shape(robot), p_.max_hull_extent)));  // the followed obstacle, even out of the laser's view
  if (remembered) sets.push_back(nearOf(*remembered));
  out.predicted.reserve(static_cast<std::size_t>(p_.horizon / p_.dt) + 2);
  out.prediction = vs_nav_obstacles::predictCollision(
      sets, robot,
      [&](const Pose2D& q, double t, double& v, double& w) {
        out.predicted.push_back(q);
        const Command c = predict(q, t);
        v = c.v;
        w = c.w;
      },
      p_.horizon, p_.dt, p_.robot_radius + p_.margin);
  const bool hit = out.prediction.collides;
  int hit_obstacle = hit && out.prediction.obstacle < static_cast<int>(obstacles.size()) ? out.prediction.obstacle : -1;
  if (hit && hit_obstacle < 0 && out.prediction.obstacle >= 0 &&
      out.prediction.obstacle < static_cast<int>(sets.size()) && out.prediction.point >= 0) {
    // a hit on remembered points (or on the kept model) is a hit on this scan's model that
    // passes nearest to them: odometry drift displaces what was seen earlier a few cm in
    // front of what is seen now, and the earlier points have no model to follow
    const Vec2 q = sets[static_cast<std::size_t>(out.prediction.obstacle)][static_cast<std::size_t>(out.prediction.point)];
    hit_obstacle = nearestModel(obstacles, q);
  }

  // `episode`: a new episode begins (else the followed obstacle changes within one)
  auto begin = [&](int j, const std::string& why, bool episode) {
    if (active_) remember();
    followed_ = obstacles[static_cast<std::size_t>(j)];
    out.cause = why;
    // an obstacle passed before: the same identity, and the same way round if lately
    const Passed* seen = nullptr;
    for (const auto& p : passed_)
      if ((!seen || p.ended > seen->ended) && near(followed_.points, p.points, p_.same_obstacle_gate)) seen = &p;
    setEpisodePoints(seen ? seen->points : vs_nav_obstacles::Points{});
    rebuildHull();
    accumulate(followed_);
    split_ = false;
    for (const auto& o : obstacles)
      if (&o != &obstacles[static_cast<std::size_t>(j)] && partOfFollowed(o, robot)) accumulate(o), split_ = true;
    rebuildHull();
    {
      const ObstacleModel& f = shape(robot);
      const auto pr = f.spline.project(Vec2(robot.x, robot.y));
      const int dir = travelDirection(f.spline, robot);
      clockwise_ = pr.side * dir > 0;  // the robot left of its travel: the obstacle on its right
      last_closest_ = pr.point;
    }
    if (seen) {
      id_ = seen->id;
      id_episodes_ = seen->episodes;
      if (episode && clock_ - seen->ended <= p_.side_memory && clockwise_ != seen->clockwise) {
        clockwise_ = seen->clockwise;
        out.side_kept = true;
        out.cause += ", round the same side as " + std::to_string(clock_ - seen->ended).substr(0, 4) + " s ago";
      } else if (episode && clock_ - seen->ended <= p_.side_memory) {
        out.side_kept = true;
      }
    } else {
      id_ = next_id_++;
      id_episodes_ = 0;
    }
    // the way round leads to an end of the obstacle that leaves no passage (a wall, another
    // obstacle closer to it than the envelope ξ0 round it plus the robot's clearance) while
    // the other end does: the other way
    if (!hullInUse(robot)) {
      const double gap = p_.avoidance.d0 + p_.robot_radius + p_.margin;
      const ObstacleModel& f = shape(robot);
      const auto pr = f.spline.project(Vec2(robot.x, robot.y));
      const int dir = clockwise_ ? (pr.side >= 0 ? 1 : -1) : (pr.side >= 0 ? -1 : 1);
      const Vec2 ahead = f.spline.point(dir > 0 ? f.spline.segments() : 0.0);
      const Vec2 behind = f.spline.point(dir > 0 ? 0.0 : f.spline.segments());
      auto closed = [&](const Vec2& end) {
        for (const auto& o : obstacles)
          if (&o != &obstacles[static_cast<std::size_t>(j)] && !partOfFollowed(o, robot))
            for (const auto& q : o.points)
              if ((q - end).squaredNorm() < gap * gap) return true;
        return false;
      };
      if (closed(ahead) && !closed(behind)) {
        clockwise_ = !clockwise_;
        out.way_reversed = true;
        out.cause += ", the other way round (no passage at the end ahead)";
      }
    }
    if (episode) {
      ++id_episodes_;
      max_same_ = std::max(max_same_, id_episodes_);
    }
  };

  if (!active_) {
    if (!hit || hit_obstacle < 0) {
      if (handover_ > 0) {
        // the hand-over after the end: λ falls linearly to 0
        const ObstacleModel& f = shape(robot);
        const auto pr = f.spline.project(Vec2(robot.x, robot.y));
        const int dir = clockwise_ ? (pr.side >= 0 ? 1 : -1) : (pr.side >= 0 ? -1 : 1);
        out.errors = envelopeErrors(f.spline, robot, dir, p_.avoidance.d0);
        out.co = avoidanceCommand(out.errors, p_.avoidance);
        out.lambda = handover_;
        out.command = blend(go, out.co, handover_);
        handover_ = std::max(0.0, handover_ - std::max(0.0, dt) / p_.handover_time);
      }
      return out;
    }
    begin(hit_obstacle, "collision predicted in " + std::to_string(out.prediction.time).substr(0, 4) + " s", true);
    line_origin_ = Pose2D{robot.x, robot.y, target_bearing};
    active_ = true;
    escape_latched_ = false;
    handover_ = 0.0;
    out.started = true;
    ++episodes_;
  } else {
    const int k = reidentify(obstacles);
    if (k >= 0) followed_ = obstacles[static_cast<std::size_t>(k)];
    // every part of it this scan shows, however the scan splits it
    int parts = 0;
    for (const auto& o : obstacles)
      if (partOfFollowed(o, robot)) accumulate(o), ++parts;
    split_ = split_ || parts >= 2;
    // one obstacle at a time (§2.4.2.1): a clearly closer one that the goal-driven motion
    // would hit takes over
    if (hit_obstacle >= 0 && hit_obstacle != k && !partOfFollowed(obstacles[static_cast<std::size_t>(hit_obstacle)], robot)) {
      const double d_new = obstacles[static_cast<std::size_t>(hit_obstacle)].spline.project(Vec2(robot.x, robot.y)).distance;
      const double d_cur = shape(robot).spline.project(Vec2(robot.x, robot.y)).distance;
      if (d_new < d_cur - p_.switch_margin) begin(hit_obstacle, "switched to a closer obstacle", false);
    }
  }
  out.obstacle = reidentify(obstacles);
  accumulate(followed_);
  rebuildHull();

  bool escape_now = false;
  auto follow = [&]() {
    const ObstacleModel& f = shape(robot);
    const auto pr = f.spline.project(Vec2(robot.x, robot.y));
    const int dir = clockwise_ ? (pr.side >= 0 ? 1 : -1) : (pr.side >= 0 ? -1 : 1);
    out.errors = envelopeErrors(f.spline, robot, dir, p_.avoidance.d0);
    out.errors.clockwise = clockwise_;
    out.clockwise = clockwise_;
    last_closest_ = out.errors.closest;
    out.co = avoidanceCommand(out.errors, p_.avoidance);
    if (target_visible) {
      escape_now = escapeCondition(go.w, out.co.w, clockwise_);  // (2.15)
    } else {
      out.virtual_used = true;
      out.w_virtual = std::clamp(virtualLineOmega(line_origin_, robot, p_.avoidance.v, p_.avoidance.k_virtual),
                                 -p_.avoidance.w_max, p_.avoidance.w_max);
      escape_now = virtualEscape(out.co.w, out.w_virtual);  // §3.5.5.3
    }
  };
  follow();
  // inside the concave part of the obstacle (within the hull of its points, a scan having
  // split it): the convex model gives no way round the approach accepts; model-free steps
  // towards the opening until outside, then the hull is followed
  if (split_ && !hull_vertices_.empty() && extent(hull_vertices_) <= p_.max_hull_extent &&
      vs_nav_obstacles::insideConvex(hull_vertices_, Vec2(robot.x, robot.y))) {
    const auto opening = openingOfHull();
    Vec2 toward = Vec2::Zero();
    for (const auto& v : hull_vertices_) toward += v / double(hull_vertices_.size());
    if (opening) toward = *opening + (*opening - toward).normalized() * (p_.robot_radius + p_.avoidance.d0);
    vs_nav_obstacles::Points pts;
    for (const auto& set : sets) pts.insert(pts.end(), set.begin(), set.end());
    ModelFreeParams mp;
    mp.v_max = p_.avoidance.v;
    mp.w_max = p_.avoidance.w_max;
    mp.horizon = p_.model_free_horizon;
    mp.dt = p_.dt;
    mp.clearance = p_.robot_radius + p_.margin;
    const ModelFreeStep step = modelFreeStep(pts, robot, toward, mp);
    out.model_free = true;
    if (!model_free_) {
      out.model_free_started = true;
      out.cause = "inside the concave part of the obstacle: its convex model gives no way round; model-free steps "
                  "towards " + std::string(opening ? "its opening" : "outside");
    }
    model_free_ = true;
    out.co = step.command;
    out.lambda = 1.0;
    out.command = out.co;
    out.active = true;
    out.obstacle_id = id_;
    out.obstacle_episodes = id_episodes_;
    escape_latched_ = false;
    return out;
  }
  model_free_ = false;
  // the escape holds for the followed obstacle but the goal-driven motion would hit another
  // one: this avoidance is over, the next one begins on that obstacle (§2.4.2.1, one at a
  // time). Waiting instead for a roll-out clear of both circles the first obstacle
  if (!out.started && escape_now && hit_obstacle >= 0 && hit_obstacle != out.obstacle &&
      !partOfFollowed(obstacles[static_cast<std::size_t>(hit_obstacle)], robot)) {
    begin(hit_obstacle, "handed over to the obstacle ahead", true);
    ++episodes_;
    escape_latched_ = false;
    out.handed_over = true;
    out.obstacle = hit_obstacle;
    follow();
  }
  if (hit) escape_latched_ = false;
  else if (escape_now) escape_latched_ = true;
  out.escape = escape_now || escape_latched_;
  out.lambda = blendingWeight(std::abs(out.errors.delta_obs), out.escape, p_.avoidance);
  out.command = blend(go, out.co, out.lambda);  // (2.12)
  out.active = true;
  out.obstacle_id = id_;
  out.obstacle_episodes = id_episodes_;

  // the end: the escape holds and the goal-driven motion is predicted to stay clear
  if (escape_latched_) {
    // ... no closer than ξ0, nor than the robot already is
    double nearest = 1e9;
    for (const auto& set : sets)
      for (const auto& q : set) nearest = std::min(nearest, (q - Vec2(robot.x, robot.y)).norm());
    const double clearance =
        std::max(p_.robot_radius + p_.margin,
                 std::min(p_.end_clearance > 0 ? p_.end_clearance : p_.avoidance.d0, nearest - 0.01));
    const auto free = vs_nav_obstacles::predictCollision(
        sets, robot,
        [&](const Pose2D& q, double t, double& v, double& w) {
          const Command c = predict(q, t);
          v = c.v;
          w = c.w;
        },
        2 * p_.horizon, p_.dt, clearance);
    // ... and it leaves the obstacle being passed behind: all of it seen in this episode
    // (and in earlier ones on it), not only what this scan shows; no contact is the test
    // here (a goal beside the obstacle is reached closer than ξ0)
    bool leaves = true;
    if (!free.collides && p_.end_horizon > 2 * p_.horizon && episode_box_.diagonal() <= p_.max_hull_extent) {
      const auto ahead = vs_nav_obstacles::predictCollision(
          {pointsWithin(episode_points_, Vec2(robot.x, robot.y), reach)}, robot,
          [&](const Pose2D& q, double t, double& v, double& w) {
            const Command c = predict(q, t);
            v = c.v;
            w = c.w;
          },
          p_.end_horizon, p_.dt, p_.robot_radius + p_.margin);
      leaves = !ahead.collides;
      out.end_blocked = !leaves;
    }
    if (!free.collides && leaves) {
      active_ = false;
      escape_latched_ = false;
      out.active = false;
      out.ended = true;
      out.cause = out.virtual_used ? "escape (virtual line)" : "escape (2.15)";
      remember();
      handover_ = std::max(0.0, out.lambda - std::max(0.0, dt) / p_.handover_time);
    }
  }
  return out;
}

}  // namespace vs_nav_control
