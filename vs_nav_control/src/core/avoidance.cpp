#include "vs_nav_control/avoidance.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vs_nav_control {

std::string validate(const AvoidanceParams& p) {
  std::ostringstream os;
  if (!(p.d0 > 0) || !(p.d_plus > p.d0)) os << "need 0 < d0 < d_plus; ";
  if (!(p.d_e > 0 && p.d_e < p.d_plus)) os << "need 0 < d_e < d_plus (m); ";
  if (!(p.k > 0) || !(p.k_virtual > 0)) os << "k and k_virtual must be > 0 1/m; ";
  if (!(p.v > 0)) os << "v must be > 0 m/s; ";
  if (!(p.w_max > 0)) os << "w_max must be > 0; ";
  if (!(p.d_switch <= 0 || p.d_switch >= p.d0)) os << "d_switch must be >= d0 (or <= 0: d0 + v / w_max); ";
  if (!(p.k1 >= 0) || !(p.k2 >= 0) || !(p.kv > 0) || !(p.kw > 0) || !(p.Dx > 0)) os << "potential-field gains must be positive; ";
  return os.str();
}

int travelDirection(const vs_nav_obstacles::BSpline& s, const Pose2D& robot) {
  const auto pr = s.project(Vec2(robot.x, robot.y));
  return pr.tangent.dot(Vec2(std::cos(robot.theta), std::sin(robot.theta))) >= 0 ? 1 : -1;
}

EnvelopeErrors envelopeErrors(const vs_nav_obstacles::BSpline& s, const Pose2D& robot, int direction, double d0) {
  EnvelopeErrors e;
  const Vec2 R(robot.x, robot.y);
  const auto pr = s.project(R);
  const Vec2 T = double(direction) * pr.tangent, N(-T.y(), T.x());
  const double ordinate = (R - pr.point).dot(N);
  e.delta_obs = (ordinate >= 0 ? 1.0 : -1.0) * pr.distance;
  e.alpha = wrapAngle(robot.theta - std::atan2(T.y(), T.x()));  // (2.10b)
  e.chi_obs = direction * pr.curvature;
  const double d0s = e.delta_obs >= 0 ? d0 : -d0;  // ξ0 on the robot's side
  e.delta = e.delta_obs - d0s;                     // (2.10a)
  // (2.10c): χ = 1 / (1/χ_obs + d0), d0 counted away from the curve's centre of curvature;
  // with ordinates positive to the left (towards the centre when χ_obs > 0) that is
  // χ_obs / (1 - d0s χ_obs). On the convex side (the robot outside the bend) it is bounded
  // by 1/d0 whatever the spline's wiggles; on the concave side — only noise, the chains
  // being convex — it is not amplified
  e.chi = e.chi_obs / std::max(1.0, 1.0 - d0s * e.chi_obs);
  e.closest = pr.point;
  e.clockwise = e.delta_obs > 0;  // the obstacle is on the robot's right
  return e;
}

double pathFollowingOmega(double v, double delta, double alpha, double chi, double k) {
  return -v * (k * delta + alpha + 2 * k * std::sin(alpha) - chi * std::cos(alpha));  // (2.11)
}

double repulsiveForce(double d, const AvoidanceParams& p) {
  d = std::max(d, 1e-3);
  if (d > p.d_plus) return 0.0;
  return p.k1 / (d * d) * (1.0 / d - 1.0 / p.d_plus) - p.k2 * (d - p.d_plus);  // (2.17)
}

double forceDirection(double alpha, double d, double d0, bool clockwise) {
  // (2.18), with α measured from the curve's tangent to the heading as in (2.10b) — the
  // thesis measures it the other way round: from the obstacle's normal at contact to its
  // tangent on ξ0
  const double a = -alpha, turn = M_PI / 2 * (1.0 - d / d0);
  return clockwise ? a + turn : a - turn;
}

Command avoidanceCommand(const EnvelopeErrors& e, const AvoidanceParams& p) {
  Command c;
  if (p.method == AvoidanceMethod::kPathFollowing) {
    c.v = p.v;
    c.w = pathFollowingOmega(p.v, e.delta, e.alpha, e.chi, p.k);
  } else {
    const double d = std::abs(e.delta_obs);
    const double F = std::min(repulsiveForce(d, p), 10.0);
    const double beta = forceDirection(e.alpha, d, p.d0, e.clockwise);
    c.v = std::clamp(p.kv * F * std::cos(beta), 0.0, p.v);  // (2.19), never backwards into it
    c.w = p.kw / p.Dx * F * std::sin(beta);
  }
  c.w = std::clamp(c.w, -p.w_max, p.w_max);
  return c;
}

double blendingWeight(double d, bool escape, const AvoidanceParams& p) {
  double lambda;
  if (p.switching == Switching::kDirect) {  // (2.13)
    const double d_switch = p.d_switch > 0 ? p.d_switch : p.d0 + p.v / p.w_max;
    lambda = d >= d_switch ? 0.0 : (escape ? 0.0 : 1.0);
  } else {  // (2.14)
    if (d >= p.d_plus) lambda = 0.0;
    else if (!escape && d >= p.d0) lambda = (p.d_plus - d) / (p.d_plus - p.d0);
    else if (escape && d >= p.d_e) lambda = (p.d_plus - d) / (p.d_plus - p.d_e);
    else lambda = 1.0;
  }
  return std::clamp(lambda, 0.0, 1.0);
}

Command blend(const Command& go, const Command& co, double lambda) {
  return Command{(1 - lambda) * go.v + lambda * co.v, (1 - lambda) * go.w + lambda * co.w};  // (2.12)
}

bool escapeCondition(double w_go, double w_co, bool clockwise) {
  return clockwise ? w_go > w_co : w_go < w_co;  // (2.15)
}

double virtualLineOmega(const Pose2D& o, const Pose2D& r, double v, double k) {
  const double lateral = -(r.x - o.x) * std::sin(o.theta) + (r.y - o.y) * std::cos(o.theta);
  return pathFollowingOmega(v, lateral, wrapAngle(r.theta - o.theta), 0.0, k);
}

bool virtualEscape(double w_co, double w_virtual) {
  return std::abs(w_co) > std::abs(w_virtual) && (w_co > 0) == (w_virtual > 0);
}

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
  if (!(p.avoidance.d0 > p.robot_radius)) os << "d0 must exceed robot_radius (the envelope would touch the obstacle); ";
  return os.str();
}

AvoidanceSupervisor::AvoidanceSupervisor(const SupervisorParams& p) : p_(p) {
  const auto err = validate(p_);
  if (!err.empty()) throw std::invalid_argument("bad avoidance parameters: " + err);
}

int AvoidanceSupervisor::reidentify(const std::vector<ObstacleModel>& obstacles) const {
  int best = -1;
  double best_d = p_.reid_gate;
  for (std::size_t j = 0; j < obstacles.size(); ++j) {
    if (obstacles[j].spline.empty()) continue;
    const double d = obstacles[j].spline.project(last_closest_).distance;
    if (d < best_d) best_d = d, best = static_cast<int>(j);
  }
  return best;
}

SupervisorOutput AvoidanceSupervisor::update(const std::vector<ObstacleModel>& obstacles, const Pose2D& robot,
                                             const Command& go, const GoalPredictor& predict, bool target_visible,
                                             double target_bearing, double dt,
                                             const vs_nav_obstacles::Points* remembered) {
  SupervisorOutput out;
  out.go = go;
  out.command = go;

  // collision prediction (§2.3.1) of the goal-driven controller, all the time
  // only the points the roll-outs can reach (the end's check looks twice as far)
  const double reach = predictionReach(p_);
  const Vec2 at(robot.x, robot.y);
  auto nearOf = [&](const vs_nav_obstacles::Points& pts) { return pointsWithin(pts, at, reach); };
  std::vector<vs_nav_obstacles::Points> sets;  // index i: obstacles[i]
  sets.reserve(obstacles.size() + 2);
  for (const auto& o : obstacles) sets.push_back(nearOf(o.points));
  if (active_) sets.push_back(nearOf(followed_.points));  // the followed obstacle, even out of the laser's view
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
    double best = p_.reid_gate;
    for (std::size_t j = 0; j < obstacles.size(); ++j) {
      if (obstacles[j].spline.empty()) continue;
      const double d = obstacles[j].spline.project(q).distance;
      if (d < best) best = d, hit_obstacle = static_cast<int>(j);
    }
  }

  auto begin = [&](int j, const std::string& why) {
    followed_ = obstacles[static_cast<std::size_t>(j)];
    const auto pr = followed_.spline.project(Vec2(robot.x, robot.y));
    const int dir = travelDirection(followed_.spline, robot);
    clockwise_ = pr.side * dir > 0;  // the robot left of its travel: the obstacle on its right
    last_closest_ = pr.point;
    out.cause = why;
  };

  if (!active_) {
    if (!hit || hit_obstacle < 0) {
      if (handover_ > 0) {
        // the hand-over after the end: λ falls linearly to 0
        const auto pr = followed_.spline.project(Vec2(robot.x, robot.y));
        const int dir = clockwise_ ? (pr.side >= 0 ? 1 : -1) : (pr.side >= 0 ? -1 : 1);
        out.errors = envelopeErrors(followed_.spline, robot, dir, p_.avoidance.d0);
        out.co = avoidanceCommand(out.errors, p_.avoidance);
        out.lambda = handover_;
        out.command = blend(go, out.co, handover_);
        handover_ = std::max(0.0, handover_ - std::max(0.0, dt) / p_.handover_time);
      }
      return out;
    }
    begin(hit_obstacle, "collision predicted in " + std::to_string(out.prediction.time).substr(0, 4) + " s");
    line_origin_ = Pose2D{robot.x, robot.y, target_bearing};
    active_ = true;
    escape_latched_ = false;
    handover_ = 0.0;
    out.started = true;
    ++episodes_;
  } else {
    const int k = reidentify(obstacles);
    if (k >= 0) followed_ = obstacles[static_cast<std::size_t>(k)];
    // one obstacle at a time (§2.4.2.1): a clearly closer one that the goal-driven motion
    // would hit takes over
    if (hit_obstacle >= 0 && hit_obstacle != k) {
      const double d_new = obstacles[static_cast<std::size_t>(hit_obstacle)].spline.project(Vec2(robot.x, robot.y)).distance;
      const double d_cur = followed_.spline.project(Vec2(robot.x, robot.y)).distance;
      if (d_new < d_cur - p_.switch_margin) begin(hit_obstacle, "switched to a closer obstacle");
    }
  }
  out.obstacle = reidentify(obstacles);

  bool escape_now = false;
  auto follow = [&]() {
    const auto pr = followed_.spline.project(Vec2(robot.x, robot.y));
    const int dir = clockwise_ ? (pr.side >= 0 ? 1 : -1) : (pr.side >= 0 ? -1 : 1);
    out.errors = envelopeErrors(followed_.spline, robot, dir, p_.avoidance.d0);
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
  // the escape holds for the followed obstacle but the goal-driven motion would hit another
  // one: this avoidance is over, the next one begins on that obstacle (§2.4.2.1, one at a
  // time). Waiting instead for a roll-out clear of both circles the first obstacle
  if (!out.started && escape_now && hit_obstacle >= 0 && hit_obstacle != out.obstacle &&
      obstacles[static_cast<std::size_t>(hit_obstacle)].spline.project(last_closest_).distance > p_.reid_gate) {
    begin(hit_obstacle, "handed over to the obstacle ahead");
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
    if (!free.collides) {
      active_ = false;
      escape_latched_ = false;
      out.active = false;
      out.ended = true;
      out.cause = out.virtual_used ? "escape (virtual line)" : "escape (2.15)";
      handover_ = std::max(0.0, out.lambda - std::max(0.0, dt) / p_.handover_time);
    }
  }
  return out;
}

}  // namespace vs_nav_control
