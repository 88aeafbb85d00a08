// Headless camera rendering of a SceneGeometry with MRPT's CFBORender (EGL, Mesa's
// llvmpipe: no display, no GPU). No ROS.
#pragma once

#include <map>
#include <memory>
#include <utility>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "vs_nav_sim/camera.h"
#include "vs_nav_sim/geometry.h"

namespace vs_nav_sim {

class SceneRenderer {
 public:
  /// `near_clip`/`far_clip` in metres. The near clip stays >= 0.1 m so the depth buffer
  /// keeps posters apart from the walls they hang on at every distance.
  SceneRenderer(const SceneGeometry& geometry, double near_clip = 0.3, double far_clip = 60.0);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  /// Renders the view of a pinhole camera whose optical frame (z fwd, x right, y down) is
  /// at `T_world_optical`. Returns a BGR8 image of K.width x K.height. The first call for
  /// a given size creates an offscreen context (~250 ms); later calls reuse it.
  /// Must be called from the thread that constructed the renderer.
  cv::Mat render(const PinholeIntrinsics& K, const Eigen::Isometry3d& T_world_optical);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vs_nav_sim
