// Analytic laser scenes — segments and circles, ray cast exactly — for tests, benchmarks and
// the control package's kinematic harness. No ROS.
#pragma once

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "vs_nav_obstacles/scan.h"
#include "vs_nav_obstacles/types.h"

namespace vs_nav_obstacles::testing {

// (in namespace testing: a test utility, not part of the pipeline)

struct Segment {
  Vec2 a, b;
};
struct Circle {
  Vec2 c;
  double r;
};

struct Scene {
  std::vector<Segment> segments;
  std::vector<Circle> circles;

  void box(const Vec2& c, double sx, double sy, double yaw = 0.0) {
    const double cy = std::cos(yaw), sn = std::sin(yaw);
    Vec2 p[4];
    const double hx = sx / 2, hy = sy / 2;
    const Vec2 l[4] = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
    for (int i = 0; i < 4; ++i) p[i] = c + Vec2(cy * l[i].x() - sn * l[i].y(), sn * l[i].x() + cy * l[i].y());
    for (int i = 0; i < 4; ++i) segments.push_back({p[i], p[(i + 1) % 4]});
  }
  void polyline(const std::vector<Vec2>& p) {
    for (std::size_t i = 0; i + 1 < p.size(); ++i) segments.push_back({p[i], p[i + 1]});
  }

  double cast(const Vec2& o, const Vec2& d) const {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& s : segments) {
      const Vec2 e = s.b - s.a;
      const double den = d.x() * e.y() - d.y() * e.x();
      if (std::abs(den) < 1e-15) continue;
      const Vec2 w = s.a - o;
      const double t = (w.x() * e.y() - w.y() * e.x()) / den;
      const double u = (w.x() * d.y() - w.y() * d.x()) / den;
      if (t >= 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    for (const auto& c : circles) {
      const Vec2 oc = o - c.c;
      const double b = oc.dot(d), cc = oc.squaredNorm() - c.r * c.r, disc = b * b - cc;
      if (disc < 0) continue;
      const double t = -b - std::sqrt(disc);
      if (t >= 0) best = std::min(best, t);
    }
    return best;
  }

  /// Distance from p to the nearest segment or circle boundary.
  double distance(const Vec2& p) const {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& s : segments) {
      const Vec2 e = s.b - s.a;
      const double u = std::clamp((p - s.a).dot(e) / e.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (s.a + u * e - p).norm());
    }
    for (const auto& c : circles) best = std::min(best, std::abs((p - c.c).norm() - c.r));
    return best;
  }
};

struct LaserSpec {
  double angle_min = -341 * 2 * M_PI / 1024;
  double angle_increment = 2 * M_PI / 1024;
  int beams = 683;
  double range_min = 0.02, range_max = 5.0;
  double noise = 0.0;         ///< m
  double outlier_rate = 0.0;  ///< salt and pepper
  unsigned seed = 1;
};

/// A scan of `scene` from a laser at `origin` (heading 0), no returns beyond range_max = +inf.
inline ScanInput scanOf(const Scene& scene, const LaserSpec& L = LaserSpec{}, const Vec2& origin = Vec2::Zero()) {
  ScanInput s;
  s.angle_min = L.angle_min;
  s.angle_increment = L.angle_increment;
  s.angle_max = L.angle_min + (L.beams - 1) * L.angle_increment;
  s.range_min = L.range_min;
  s.range_max = L.range_max;
  std::mt19937 rng(L.seed);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int i = 0; i < L.beams; ++i) {
    const double a = L.angle_min + i * L.angle_increment;
    double r = scene.cast(origin, Vec2(std::cos(a), std::sin(a)));
    const double g = N(rng), u = U(rng), o = U(rng);
    if (u < L.outlier_rate) r = L.range_min + o * (L.range_max - L.range_min);
    else if (std::isfinite(r)) r += L.noise * g;
    s.ranges.push_back(r > L.range_max ? std::numeric_limits<float>::infinity() : static_cast<float>(r));
  }
  return s;
}

}  // namespace vs_nav_obstacles::testing
