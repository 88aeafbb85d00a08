// What a camera can see of a poster: its printed corners, and whether a point is in plain
// sight of the camera through the solid geometry (walls with their heights and thickness,
// boxes, cylinders: the triangles the cameras render and the laser hits). No ROS.
#pragma once

#include <array>

#include <Eigen/Core>

#include "vs_nav_sim/physics.h"
#include "vs_nav_sim/world.h"

namespace vs_nav_sim {

/// The corners of a poster's printed image, map frame: top-left, top-right, bottom-right,
/// bottom-left as a viewer in front of it sees them (the image's own corners).
std::array<Eigen::Vector3d, 4> posterCorners(const Poster& p);

/// How much short of a target the line of sight stops (m): the target's own surface, and
/// the wall a poster is mounted on 5 mm behind it, must not hide it.
constexpr double kSightMargin = 0.02;

/// True when the segment from `eye` to `target`, its last `margin` metres excepted, meets
/// no solid triangle of `physics` (3-D: a ray over a low box is not blocked by it). A target
/// closer than `margin` is in sight.
bool inSight(const PhysicsWorld& physics, const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
             double margin = kSightMargin);

/// True when the poster's four corners and its centre are all in sight from `eye`.
bool posterUnoccluded(const PhysicsWorld& physics, const Poster& p, const Eigen::Vector3d& eye,
                      double margin = kSightMargin);

}  // namespace vs_nav_sim
