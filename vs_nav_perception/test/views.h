// Test and benchmark views of the poster: the goal's reference image and views from other
// poses rendered by the simulator's core, and synthetic warps by known constrained
// homographies, each with its true homography.
#pragma once

#include <memory>
#include <random>
#include <string>

#include <opencv2/core.hpp>

#include "vs_nav_perception/camera.h"
#include "vs_nav_perception/estimation.h"
#include "vs_nav_sim/camera.h"
#include "vs_nav_sim/geometry.h"
#include "vs_nav_sim/physics.h"
#include "vs_nav_sim/renderer.h"
#include "vs_nav_sim/world.h"
#include "vs_nav_sim/world_geometry.h"

namespace vs_nav_perception::testing {

/// A world rendered by the simulator's core; the poster of interest is posters[index].
class PosterScene {
 public:
  explicit PosterScene(const std::string& world_file, int poster = 0);

  const Intrinsics& K() const { return K_; }
  const vs_nav_sim::World& world() const { return world_; }

  /// The camera image for a robot at (x, y, yaw) (map), BGR.
  cv::Mat render(double x, double y, double yaw);
  /// The poster's corners (TL TR BR BL) as seen from there (pixels); false if behind.
  bool corners(double x, double y, double yaw, Quad& out) const;
  /// Camera (optical) pose in map for a robot pose.
  Pose3 cameraPose(double x, double y, double yaw) const;
  /// The poster's plane in map.
  Plane planeInMap() const;
  /// True when something solid stands between the camera and one of the poster's corners.
  bool occluded(double x, double y, double yaw) const;

 private:
  vs_nav_sim::World world_;
  vs_nav_sim::SceneGeometry geometry_;
  std::unique_ptr<vs_nav_sim::SceneRenderer> renderer_;
  std::unique_ptr<vs_nav_sim::PhysicsWorld> physics_;
  vs_nav_sim::PinholeIntrinsics sim_K_ = vs_nav_sim::simulatedCamera();
  vs_nav_sim::Mount mount_;
  Intrinsics K_;
  int poster_;
};

/// The reference-to-current homography of a camera that rotated by `yaw` about its y axis
/// and moved by (tx, 0, tz) (in the reference camera frame) with respect to a plane given
/// in the reference frame: G = K (R + t nᵀ / d) K⁻¹ with T_cur_ref the inverse motion.
Mat3 constrainedG(const Intrinsics& K, double yaw, double tx, double tz, const Plane& plane_in_ref);

/// Warps `reference` by G into a new image of the same size, then blurs (Gaussian sigma,
/// px, 0 = none) and adds Gaussian noise (grey levels).
cv::Mat warpView(const cv::Mat& reference, const Mat3& G, double blur_sigma, double noise, unsigned seed);

/// Mean corner distance (px) between two homographies applied to a region.
double cornerError(const Mat3& G, const Mat3& G_true, const Quad& region);

}  // namespace vs_nav_perception::testing
