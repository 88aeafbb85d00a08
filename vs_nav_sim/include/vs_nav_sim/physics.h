// Laser ray casting and robot collision checks with Bullet, against the solid triangles
// of the SceneGeometry (the same ones the cameras render). No ROS.
#pragma once

#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vs_nav_sim/camera.h"
#include "vs_nav_sim/geometry.h"
#include "vs_nav_sim/types.h"

namespace vs_nav_sim {

/// A planar scanner (Hokuyo URG-04LX by default: 240° in 683 steps of 360°/1024 ≈ 0.352°,
/// 0.02–5.0 m, 10 Hz).
struct LaserModel {
  double angle_min = -341 * 2.0 * M_PI / 1024;  ///< rad, first beam (counter-clockwise from x)
  double angle_increment = 2.0 * M_PI / 1024;   ///< rad
  int beams = 683;
  double range_min = 0.02;      ///< m
  double range_max = 5.0;       ///< m
  double range_noise = 0.01;    ///< m, std. dev. of Gaussian range noise
  double outlier_rate = 0.005;  ///< fraction of beams replaced by a uniform random range
  Mount mount{0.20, 0.0, 0.30, 0.0};  ///< in base_link
  double angleMax() const { return angle_min + (beams - 1) * angle_increment; }
};

std::string validate(const LaserModel& m);

struct Contact {
  bool hit = false;
  double distance = 0.0;       ///< m between the robot's disc and the nearest solid (< 0: penetration)
  Eigen::Vector2d point{0, 0}; ///< nearest point on the obstacle, map frame
  int owner = -1;              ///< SceneGeometry::owners index
};

class PhysicsWorld {
 public:
  /// `robot_radius`/`robot_height`: the collision cylinder standing on the floor.
  PhysicsWorld(const SceneGeometry& geometry, double robot_radius, double robot_height);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  /// Distance along a ray from `origin` in direction `dir` (unit) to the first solid
  /// triangle, or +inf if none within `max_range`.
  double castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range) const;

  /// Noise-free scan for a robot at `robot`: one range per beam, +inf for no return
  /// within range_max (REP 117); ranges below range_min are reported as -inf ("too close").
  std::vector<float> castScan(const Pose2D& robot, const LaserModel& m) const;

  /// Contact of the robot's disc at `robot` with the solid geometry, searching up to
  /// `search` metres away: hit is true when the disc touches or penetrates.
  Contact contact(const Pose2D& robot, double search = 0.0) const;

  /// Clearance (m) from the robot's disc to the nearest solid, capped at `max`.
  double clearance(const Pose2D& robot, double max) const;

  std::size_t solidTriangles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const SceneGeometry& geometry_;
};

/// Adds Gaussian range noise and salt-and-pepper outliers to a noise-free scan, in place.
void addLaserNoise(std::vector<float>& ranges, const LaserModel& m, std::mt19937_64& rng);

}  // namespace vs_nav_sim
