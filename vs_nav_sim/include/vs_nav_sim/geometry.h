// The world as triangles: one geometry, used both to render the cameras (MRPT) and to
// cast the laser and check collisions (Bullet), so that what is seen is what is hit.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "vs_nav_sim/world.h"

namespace vs_nav_sim {

struct Triangle {
  std::array<Eigen::Vector3d, 3> v;   ///< m, map frame, counter-clockwise seen from outside
  std::array<Eigen::Vector2d, 3> uv;  ///< texture coordinates, (0,0) = image top-left, repeats beyond 1
  Color color;                        ///< flat colour, already shaded (unlit rendering)
  int texture = -1;                   ///< index into SceneGeometry::textures, or -1
  bool solid = true;                  ///< seen by the laser and collides with the robot
  int owner = -1;                     ///< index into SceneGeometry::owners
};

struct SceneGeometry {
  std::vector<Triangle> triangles;
  std::vector<cv::Mat> textures;    ///< BGR images
  std::vector<std::string> owners;  ///< "wall[0]", "obstacle[2]", "poster[0]", "floor"
  Color background;
  Eigen::Vector2d min{0, 0}, max{0, 0};  ///< planar bounds of the solid geometry, m
};

/// Number of facets for a cylinder so that the inscribed polygon departs from the circle by
/// at most `tolerance` metres (the sagitta r (1 - cos(pi / n))). buildGeometry then
/// balances the polygon about the circle, halving the error.
int cylinderFacets(double radius, double tolerance);

/// Procedural, seeded, tileable texture (value noise over a few octaves, modulated around
/// `base`): deterministic for a given seed, with the corners and blobs that feature
/// detectors and stereo matching need.
cv::Mat noiseTexture(std::uint64_t seed, int size, const Color& base, double contrast);

/// Builds the triangles of every wall, obstacle, poster and the floor. Cylinders are
/// faceted to `cylinder_tolerance` metres.
SceneGeometry buildGeometry(const World& world, double cylinder_tolerance = 2e-4);

}  // namespace vs_nav_sim
