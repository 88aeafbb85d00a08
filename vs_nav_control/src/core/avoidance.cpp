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

}  // namespace vs_nav_control
