// Analytic geometry of a World — walls and boxes as rectangles, cylinders as circles —
// independent of the triangles the simulator renders and ray-casts: the ground truth for
// tests, benchmarks and the scenario runner. No ROS.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vs_nav_sim/world.h"

namespace vs_nav_sim {

struct Rect {
  Eigen::Vector2d c;
  double sx, sy, yaw;
};

inline std::vector<Rect> rects(const World& w) {
  std::vector<Rect> r;
  for (const auto& wall : w.walls) {
    const Eigen::Vector2d d = wall.to - wall.from;
    r.push_back({(wall.from + wall.to) / 2, d.norm(), wall.thickness, std::atan2(d.y(), d.x())});
  }
  for (const auto& o : w.obstacles)
    if (o.type == ObstacleType::Box) r.push_back({o.center, o.size.x(), o.size.y(), o.yaw});
  return r;
}

/// Ray (origin o, unit direction d) against a rotated rectangle: slab method in its frame.
inline double rayRect(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Rect& r) {
  const Eigen::Rotation2Dd Rinv(-r.yaw);
  const Eigen::Vector2d lo = Rinv * (o - r.c), ld = Rinv * d;
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  const double h[2] = {r.sx / 2, r.sy / 2};
  for (int k = 0; k < 2; ++k) {
    if (std::abs(ld[k]) < 1e-15) {
      if (std::abs(lo[k]) > h[k]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (-h[k] - lo[k]) / ld[k], b = (h[k] - lo[k]) / ld[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 > t1 || t1 < 0) return std::numeric_limits<double>::infinity();
  return t0 >= 0 ? t0 : 0.0;
}

inline double rayCircle(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Eigen::Vector2d& c, double r) {
  const Eigen::Vector2d oc = o - c;
  const double b = oc.dot(d), cc = oc.squaredNorm() - r * r;
  const double disc = b * b - cc;
  if (disc < 0) return std::numeric_limits<double>::infinity();
  const double s = std::sqrt(disc);
  const double t = -b - s;
  if (t >= 0) return t;
  return -b + s >= 0 ? 0.0 : std::numeric_limits<double>::infinity();
}

/// Range along a horizontal ray from `o` at height z: first solid surface (walls and
/// obstacles taller than z).
inline double analyticRange(const World& w, const Eigen::Vector2d& o, double angle, double z) {
  const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
  double best = std::numeric_limits<double>::infinity();
  for (const auto& wall : w.walls) {
    if (wall.height <= z) continue;
    const Eigen::Vector2d dd = wall.to - wall.from;
    best = std::min(best, rayRect(o, d, {(wall.from + wall.to) / 2, dd.norm(), wall.thickness, std::atan2(dd.y(), dd.x())}));
  }
  for (const auto& ob : w.obstacles) {
    if (ob.type == ObstacleType::Box) {
      if (ob.size.z() <= z) continue;
      best = std::min(best, rayRect(o, d, {ob.center, ob.size.x(), ob.size.y(), ob.yaw}));
    } else {
      if (ob.height <= z) continue;
      best = std::min(best, rayCircle(o, d, ob.center, ob.radius));
    }
  }
  return best;
}

struct Hit {
  double range = std::numeric_limits<double>::infinity();
  double cos_incidence = 1.0;  ///< |cos| of the angle between the ray and the surface normal
  bool curved = false;         ///< hit a cylinder (faceted in the simulator)
};

/// First solid surface along a horizontal ray from `o` at height z (walls and obstacles
/// taller than z).
inline Hit analyticHit(const World& w, const Eigen::Vector2d& o, double angle, double z) {
  const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
  Hit hit;
  for (const auto& ob : w.obstacles) {
    if (ob.type != ObstacleType::Cylinder || ob.height <= z) continue;
    const double t = rayCircle(o, d, ob.center, ob.radius);
    if (t < hit.range) {
      hit.range = t;
      hit.curved = true;
      hit.cos_incidence = std::abs(d.dot((o + t * d - ob.center) / ob.radius));
    }
  }
  Hit flat;
  flat.range = analyticRange(w, o, angle, z);
  return flat.range < hit.range ? flat : hit;
}

/// Signed distance from a point to the nearest solid's boundary: > 0 outside every solid,
/// < 0 inside one (minus the depth), in metres. Solids lower than `z` are ignored.
inline double signedDistance(const World& w, const Eigen::Vector2d& p, double z = 0.0) {
  double best = std::numeric_limits<double>::infinity();
  auto rectSigned = [&](const Rect& r) {
    const Eigen::Vector2d l = Eigen::Rotation2Dd(-r.yaw) * (p - r.c);
    const Eigen::Vector2d q(std::abs(l.x()) - r.sx / 2, std::abs(l.y()) - r.sy / 2);
    const double outside = q.cwiseMax(0.0).norm();
    return outside > 0 ? outside : std::max(q.x(), q.y());
  };
  for (const auto& wall : w.walls) {
    if (wall.height <= z) continue;
    const Eigen::Vector2d d = wall.to - wall.from;
    best = std::min(best, rectSigned({(wall.from + wall.to) / 2, d.norm(), wall.thickness, std::atan2(d.y(), d.x())}));
  }
  for (const auto& o : w.obstacles) {
    if (o.type == ObstacleType::Box) {
      if (o.size.z() > z) best = std::min(best, rectSigned({o.center, o.size.x(), o.size.y(), o.yaw}));
    } else if (o.height > z) {
      best = std::min(best, (p - o.center).norm() - o.radius);
    }
  }
  return best;
}

/// Distance from a point to the nearest solid (rectangles and circles), 0 inside.
inline double analyticDistance(const World& w, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& r : rects(w)) {
    const Eigen::Vector2d l = Eigen::Rotation2Dd(-r.yaw) * (p - r.c);
    const Eigen::Vector2d q(std::max(std::abs(l.x()) - r.sx / 2, 0.0), std::max(std::abs(l.y()) - r.sy / 2, 0.0));
    best = std::min(best, q.norm());
  }
  for (const auto& o : w.obstacles)
    if (o.type == ObstacleType::Cylinder) best = std::min(best, std::max(0.0, (p - o.center).norm() - o.radius));
  return best;
}

}  // namespace vs_nav_sim
