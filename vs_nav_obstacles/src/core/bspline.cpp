#include "vs_nav_obstacles/bspline.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vs_nav_obstacles {
namespace {

Vec2 rot90(const Vec2& v) { return Vec2(-v.y(), v.x()); }

}  // namespace

BSpline BSpline::interpolate(Points S) {
  BSpline s;
  s.vertices_ = std::move(S);
  const Points& S_ = s.vertices_;
  const int n = static_cast<int>(S_.size()) - 1;
  if (n < 0) return s;
  if (n < 2) {  // M = I for one or two vertices
    s.control_ = S_;
    return s;
  }
  s.control_.resize(S_.size());
  // (2.6)-(2.7): rows 0 and n are B = S; rows 1..n-1 are (1/6, 2/3, 1/6). Thomas algorithm:
  // forward elimination then back substitution, O(n); M is diagonally dominant, so no pivoting.
  thread_local std::vector<double> c_prime;  // scratch, one per thread
  thread_local Points d_prime;
  c_prime.assign(static_cast<std::size_t>(n + 1), 0.0);
  d_prime.resize(S_.size());
  c_prime[0] = 0.0;  // row 0: b = 1, c = 0
  d_prime[0] = S_[0];
  const double a = 1.0 / 6.0, b = 2.0 / 3.0, c = 1.0 / 6.0;
  for (int i = 1; i < n; ++i) {
    const double m = b - a * c_prime[i - 1];
    c_prime[i] = c / m;
    d_prime[i] = (S_[i] - a * d_prime[i - 1]) / m;
  }
  d_prime[n] = S_[n];  // row n: a = 0, b = 1
  s.control_[n] = d_prime[n];
  for (int i = n - 1; i >= 0; --i) s.control_[i] = d_prime[i] - c_prime[i] * s.control_[i + 1];
  return s;
}

void BSpline::locate(double t, int& i, double& u) const {
  const int n = segments();
  if (n <= 0) {
    i = 0;
    u = 0;
    return;
  }
  t = std::clamp(t, 0.0, static_cast<double>(n));
  i = std::min(static_cast<int>(std::floor(t)), n - 1);
  u = t - i;
}

void BSpline::piece(int i, Vec2& b0, Vec2& b1, Vec2& b2, Vec2& b3) const {
  const int n = segments();
  const auto& B = control_;
  b1 = B[i];
  b2 = B[i + 1];
  b0 = i == 0 ? Vec2(2.0 * B[0] - B[1]) : B[i - 1];      // phantom B_-1: relaxed start
  b3 = i + 2 > n ? Vec2(2.0 * B[n] - B[n - 1]) : B[i + 2];  // phantom B_n+1: relaxed end
}

// (A.15): S_i(u) = [u³ u² u 1] (1/6) [-1 3 -3 1; 3 -6 3 0; -3 0 3 0; 1 4 1 0] [B_i-1 B_i B_i+1 B_i+2]ᵀ
Vec2 BSpline::point(double t) const {
  if (vertices_.empty()) return Vec2::Zero();
  if (segments() == 0) return vertices_[0];
  int i;
  double u;
  locate(t, i, u);
  Vec2 b0, b1, b2, b3;
  piece(i, b0, b1, b2, b3);
  const double u2 = u * u, u3 = u2 * u;
  return ((-u3 + 3 * u2 - 3 * u + 1) * b0 + (3 * u3 - 6 * u2 + 4) * b1 + (-3 * u3 + 3 * u2 + 3 * u + 1) * b2 + u3 * b3) /
         6.0;
}

Vec2 BSpline::derivative(double t) const {
  if (segments() <= 0) return Vec2::Zero();
  int i;
  double u;
  locate(t, i, u);
  Vec2 b0, b1, b2, b3;
  piece(i, b0, b1, b2, b3);
  const double u2 = u * u;
  return ((-3 * u2 + 6 * u - 3) * b0 + (9 * u2 - 12 * u) * b1 + (-9 * u2 + 6 * u + 3) * b2 + 3 * u2 * b3) / 6.0;
}

Vec2 BSpline::secondDerivative(double t) const {
  if (segments() <= 0) return Vec2::Zero();
  int i;
  double u;
  locate(t, i, u);
  Vec2 b0, b1, b2, b3;
  piece(i, b0, b1, b2, b3);
  return ((-6 * u + 6) * b0 + (18 * u - 12) * b1 + (-18 * u + 6) * b2 + 6 * u * b3) / 6.0;
}

Vec2 BSpline::tangent(double t) const {
  const Vec2 d = derivative(t);
  const double n = d.norm();
  return n > 1e-12 ? Vec2(d / n) : Vec2(1, 0);
}

double BSpline::curvature(double t) const {
  const Vec2 d = derivative(t), dd = secondDerivative(t);
  const double n = d.norm();
  if (n < 1e-12) return 0.0;
  return (d.x() * dd.y() - d.y() * dd.x()) / (n * n * n);
}

CurveProjection BSpline::project(const Vec2& p) const {
  CurveProjection best;
  best.distance = std::numeric_limits<double>::infinity();
  if (vertices_.empty()) return best;
  if (segments() == 0) {
    best.t = 0;
    best.point = vertices_[0];
    best.distance = (p - best.point).norm();
    best.tangent = best.distance > 1e-12 ? Vec2(rot90(p - best.point).normalized() * -1.0) : Vec2(1, 0);
    best.side = 1.0;
    return best;
  }
  const int n = segments();
  // A piece lies in the convex hull of its four de Boor points, hence in their bounding
  // box: the distance to the box bounds the distance to the piece from below. Visit the
  // pieces nearest first and stop when no box can beat the best point found.
  struct Candidate {
    double bound;
    int piece;
  };
  thread_local std::vector<Candidate> order;  // scratch, one per thread
  order.clear();
  std::size_t nearest = 0;
  for (int i = 0; i < n; ++i) {
    Vec2 b0, b1, b2, b3;
    piece(i, b0, b1, b2, b3);
    const Vec2 lo = b0.cwiseMin(b1).cwiseMin(b2).cwiseMin(b3), hi = b0.cwiseMax(b1).cwiseMax(b2).cwiseMax(b3);
    const Vec2 d = (lo - p).cwiseMax(p - hi).cwiseMax(Vec2::Zero());
    order.push_back({d.squaredNorm(), i});
    if (order.back().bound < order[nearest].bound) nearest = order.size() - 1;
  }
  std::swap(order[0], order[nearest]);  // the most promising piece first, then prune the rest
  double best_t = 0, best_d2 = std::numeric_limits<double>::infinity();
  for (const Candidate& c : order) {
    if (c.bound >= best_d2) continue;
    const int i = c.piece;
    Vec2 b0, b1, b2, b3;
    piece(i, b0, b1, b2, b3);
    // (A.15) and its derivatives in u for this piece
    auto eval = [&](double u, Vec2& x, Vec2& dx, Vec2& ddx) {
      const double u2 = u * u, u3 = u2 * u;
      x = ((-u3 + 3 * u2 - 3 * u + 1) * b0 + (3 * u3 - 6 * u2 + 4) * b1 + (-3 * u3 + 3 * u2 + 3 * u + 1) * b2 + u3 * b3) / 6.0;
      dx = ((-3 * u2 + 6 * u - 3) * b0 + (9 * u2 - 12 * u) * b1 + (-9 * u2 + 6 * u + 3) * b2 + 3 * u2 * b3) / 6.0;
      ddx = ((-6 * u + 6) * b0 + (18 * u - 12) * b1 + (-18 * u + 6) * b2 + 6 * u * b3) / 6.0;
    };
    constexpr int kCoarse = 6;
    double u0 = 0, d0 = std::numeric_limits<double>::infinity();
    Vec2 x, dx, ddx;
    for (int k = 0; k <= kCoarse; ++k) {
      const double u = double(k) / kCoarse;
      eval(u, x, dx, ddx);
      const double d2 = (x - p).squaredNorm();
      if (d2 < d0) d0 = d2, u0 = u;
    }
    // Newton on g(u) = (S(u) - p)·S'(u), kept inside the piece
    double u = u0;
    for (int it = 0; it < 12; ++it) {
      eval(u, x, dx, ddx);
      const Vec2 r = x - p;
      const double g = r.dot(dx), h = dx.squaredNorm() + r.dot(ddx);
      if (!(h > 1e-15)) break;
      const double un = std::clamp(u - g / h, 0.0, 1.0);
      const bool done = std::abs(un - u) < 1e-12;
      u = un;
      if (done) break;
    }
    eval(u, x, dx, ddx);
    const double du2 = (x - p).squaredNorm();
    if (du2 < d0) d0 = du2, u0 = u;
    if (d0 < best_d2) best_d2 = d0, best_t = i + u0;
  }
  best.t = best_t;
  best.point = point(best_t);
  best.distance = std::sqrt(best_d2);
  best.tangent = tangent(best_t);
  best.curvature = curvature(best_t);
  const double z = best.tangent.x() * (p.y() - best.point.y()) - best.tangent.y() * (p.x() - best.point.x());
  best.side = z >= 0 ? 1.0 : -1.0;
  return best;
}

PathErrors BSpline::pathErrors(const Pose2D& robot) const {
  PathErrors e;
  const Vec2 R(robot.x, robot.y);
  e.projection = project(R);
  const Vec2 heading(std::cos(robot.theta), std::sin(robot.theta));
  // the Frenet frame moves along the curve in the robot's direction of motion
  e.direction = e.projection.tangent.dot(heading) >= 0 ? 1 : -1;
  const Vec2 T = double(e.direction) * e.projection.tangent;
  const Vec2 N = rot90(T);
  // the ordinate in that frame; at the curve's ends, where R - R' is not normal to the
  // curve, the distance itself with the side's sign
  const double ordinate = (R - e.projection.point).dot(N);
  e.delta_obs = (ordinate >= 0 ? 1.0 : -1.0) * e.projection.distance;
  e.alpha_obs = wrapAngle(robot.theta - std::atan2(T.y(), T.x()));
  e.chi_obs = e.direction * e.projection.curvature;
  return e;
}

Points BSpline::sample(int per_segment) const {
  Points out;
  if (vertices_.empty()) return out;
  if (segments() == 0) return {vertices_[0]};
  per_segment = std::max(per_segment, 1);
  const int total = segments() * per_segment;
  for (int k = 0; k <= total; ++k) out.push_back(point(double(k) / per_segment));
  return out;
}

Points envelope(const BSpline& s, double distance, double side, int per_segment) {
  Points out;
  if (s.empty()) return out;
  constexpr int kCap = 8;
  if (s.segments() == 0) {
    for (int k = 0; k <= 4 * kCap; ++k) {
      const double a = 2.0 * M_PI * k / (4 * kCap);
      out.push_back(s.vertices()[0] + distance * Vec2(std::cos(a), std::sin(a)));
    }
    return out;
  }
  auto arc = [&](const Vec2& c, const Vec2& from, const Vec2& to) {
    const double a0 = std::atan2(from.y(), from.x());
    const double da = wrapAngle(std::atan2(to.y(), to.x()) - a0);
    for (int k = 0; k < kCap; ++k) {
      const double a = a0 + da * k / kCap;
      out.push_back(c + distance * Vec2(std::cos(a), std::sin(a)));
    }
  };
  const double n = s.segments();
  const Vec2 t0 = s.tangent(0), t1 = s.tangent(n);
  arc(s.point(0), -t0, side * rot90(t0));
  const Points samples = s.sample(per_segment);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double t = double(k) / std::max(per_segment, 1);
    out.push_back(samples[k] + distance * side * rot90(s.tangent(t)));
  }
  arc(s.point(n), side * rot90(t1), t1);
  out.push_back(s.point(n) + distance * t1);
  return out;
}

}  // namespace vs_nav_obstacles
