// The stereo odometry tests' fixtures: the simulator's stereo pair (its defaults), rendered
// from robot poses in a shipped world, runs along paths scored against the truth, and exact
// circle matches and motions for the geometry.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "vs_nav_perception/motion_fit.h"
#include "vs_nav_perception/stereo_odometry.h"
#include "vs_nav_perception/stereo_trajectory.h"
#include "vs_nav_sim/camera.h"
#include "vs_nav_sim/physics.h"
#include "vs_nav_sim/renderer.h"
#include "vs_nav_sim/simulation.h"
#include "vs_nav_sim/world.h"
#include "vs_nav_sim/world_geometry.h"

namespace vs_nav_perception::test {

/// The simulator's stereo pair, as its defaults make it.
inline StereoCamera simCamera() {
  const vs_nav_sim::StereoSensor sim;
  StereoCamera c;
  static_cast<vs_nav_common::PinholeIntrinsics&>(c) = sim.K;
  c.baseline = sim.baseline;
  return c;
}

/// The simulator's stereo pair (its default mounting: left camera 6 cm left of the axis,
/// 0.9 m up), rendered from a robot pose in a shipped world.
class StereoRig {
 public:
  explicit StereoRig(const std::string& world = "thesis_experiment.yaml") {
    world_ = vs_nav_sim::loadWorld(std::string(VS_NAV_SIM_WORLDS) + "/" + world);
    geometry_ = vs_nav_sim::buildGeometry(world_);
    renderer_ = std::make_unique<vs_nav_sim::SceneRenderer>(geometry_);
    physics_ = std::make_unique<vs_nav_sim::PhysicsWorld>(geometry_, world_.robot.radius, world_.robot.height);
    const vs_nav_sim::StereoSensor sim;
    K_ = sim.K;
    mount_ = sim.mount;
    baseline_ = sim.baseline;
  }
  /// The true disparity of the left pixel `m` (ray cast to the scene), or -1.
  double trueDisparity(double x, double y, double yaw, const Vec2& m) const {
    const Pose3 Tl = leftCamera(x, y, yaw);
    const Vec3 ray = Tl.linear() * Vec3((m.x() - K_.cx) / K_.fx, (m.y() - K_.cy) / K_.fy, 1.0);
    const double r = physics_->castRay(Tl.translation(), ray.normalized(), 50.0);
    if (!std::isfinite(r)) return -1;
    const double Z = r / ray.norm();
    return K_.fx * baseline_ / Z;
  }
  /// mono8 left and right views for the robot at (x, y, yaw)
  void render(double x, double y, double yaw, cv::Mat& left, cv::Mat& right) {
    const Pose3 Tl = vs_nav_sim::opticalInWorld({x, y, yaw}, mount_);
    Pose3 Tr = Tl;
    Tr.translation() += Tl.linear() * Vec3(baseline_, 0, 0);
    cv::cvtColor(renderer_->render(K_, Tl), left, cv::COLOR_BGR2GRAY);
    cv::cvtColor(renderer_->render(K_, Tr), right, cv::COLOR_BGR2GRAY);
  }
  Pose3 leftCamera(double x, double y, double yaw) const { return vs_nav_sim::opticalInWorld({x, y, yaw}, mount_); }
  /// the left camera (optical) in base_link
  Pose3 mount() const { return vs_nav_sim::opticalInWorld({0, 0, 0}, mount_); }

 private:
  vs_nav_sim::World world_;
  vs_nav_sim::SceneGeometry geometry_;
  std::unique_ptr<vs_nav_sim::SceneRenderer> renderer_;
  std::unique_ptr<vs_nav_sim::PhysicsWorld> physics_;
  vs_nav_sim::PinholeIntrinsics K_;
  vs_nav_sim::Mount mount_;
  double baseline_ = 0.0;
};

struct Pose2 {
  double x, y, yaw;
};

inline double angleOf(const Mat3& R) { return Eigen::AngleAxisd(R).angle(); }
inline double yawOfPose(const Pose3& T) { return std::atan2(T(1, 0), T(0, 0)); }
/// A trajectory's first pair: the origin
inline StereoFrame firstPair() {
  StereoFrame f;
  f.first = f.trusted = f.new_key = true;
  return f;
}
/// A trusted pair, its own key pair, moved by the camera motion C from the previous one
inline StereoFrame trustedStep(const Pose3& C = Pose3::Identity()) {
  StereoFrame f;
  f.trusted = f.motion.ok = f.new_key = true;
  f.motion.T_prev_cur = f.T_key_cur = C;
  f.motion.covariance = Mat6::Identity() * 1e-10;
  return f;
}

struct RunStats {
  double max_fit_translation_error = 0, max_fit_rotation_error = 0;  ///< each fit (from its key pair), m, rad
  double max_path_error = 0;                                         ///< the pose against the truth along the way, m
  Pose3 final_error = Pose3::Identity();
  double distance = 0;
  int untrusted = 0, frames = 0, keys = 0, refined = 0;
  int refined_after_key = 0;  ///< refinements made at the pair right after a key pair's renewal
  double mean_ms = 0;
};

inline Pose3 basePose(const Pose2& p) {
  Pose3 T = Pose3::Identity();
  T.translation() = Vec3(p.x, p.y, 0);
  T.linear() = Eigen::AngleAxisd(p.yaw, Vec3::UnitZ()).toRotationMatrix();
  return T;
}

/// VO along `path` (robot poses, 15 Hz), every pair against the truth.
inline RunStats runPath(StereoRig& rig, const std::vector<Pose2>& path) {
  StereoOdometry vo(simCamera(), StereoOdometryParams{}, rig.mount());
  StereoTrajectory traj(rig.mount(), StereoTrajectory::Params{});
  RunStats s;
  cv::Mat l, r;
  double ms = 0;
  std::size_t key = 0;
  bool last_new_key = false;
  for (std::size_t k = 0; k < path.size(); ++k) {
    rig.render(path[k].x, path[k].y, path[k].yaw, l, r);
    const double t = k / 15.0;
    const StereoFrame f = vo.process(l, r, t);
    const auto& st = traj.add(f, t);
    ms += f.ms;
    ++s.frames;
    if (k > 0) s.distance += std::hypot(path[k].x - path[k - 1].x, path[k].y - path[k - 1].y);
    const Pose3 truth = basePose(path.front()).inverse() * basePose(path[k]);
    const Pose3 e = truth.inverse() * st.T_odom_base;
    s.max_path_error = std::max(s.max_path_error, e.translation().norm());
    if (k > 0 && !f.trusted) {
      ++s.untrusted;
      std::printf("pair %zu untrusted: %s\n", k, f.reason.c_str());
    } else if (k > 0) {
      const Pose3 fit_truth = rig.leftCamera(path[key].x, path[key].y, path[key].yaw).inverse() *
                              rig.leftCamera(path[k].x, path[k].y, path[k].yaw);
      const Pose3 fe = fit_truth.inverse() * f.motion.T_prev_cur;
      s.max_fit_translation_error = std::max(s.max_fit_translation_error, fe.translation().norm());
      s.max_fit_rotation_error = std::max(s.max_fit_rotation_error, angleOf(fe.linear()));
      if (std::getenv("VS_NAV_VO_TRACE"))
        std::printf("pair %zu: fit error %.2f mm %.3f deg (key %zu, %d points, %d circles, %d inliers, rms %.2f px)%s\n", k,
                    1e3 * fe.translation().norm(), angleOf(fe.linear()) * 180 / M_PI, key, f.features, f.circle_matches,
                    f.inliers, f.rms, f.new_key ? " new key" : "");
    }
    s.refined_after_key += f.refined && last_new_key;
    last_new_key = f.new_key;
    if (f.new_key) key = k, ++s.keys;
    s.refined += f.refined;
    if (k + 1 == path.size()) s.final_error = e;
  }
  s.mean_ms = ms / s.frames;
  std::printf("%d pairs (%d keys), %d untrusted, %.2f m: fits within %.2f mm %.4f deg; path within %.1f mm; final %.1f mm "
              "%.3f deg; %.1f ms/pair\n",
              s.frames, s.keys, s.untrusted, s.distance, 1e3 * s.max_fit_translation_error,
              s.max_fit_rotation_error * 180 / M_PI, 1e3 * s.max_path_error, 1e3 * s.final_error.translation().norm(),
              angleOf(s.final_error.linear()) * 180 / M_PI, s.mean_ms);
  return s;
}


/// The circle match of a point X of the previous left camera after the motion T (the
/// current camera in the previous one), `n` added to the current pair's (right, left) pixels.
inline CircleMatch circleMatchOf(const StereoCamera& c, const Pose3& T, const Vec3& X, const Vec2& n_right = Vec2::Zero(),
                          const Vec2& n_left = Vec2::Zero()) {
  const Vec3 Y = T.inverse() * X;
  return {projectLeft(c, X), projectRight(c, X), projectRight(c, Y) + n_right, projectLeft(c, Y) + n_left};
}


/// base_link's motion along an arc (chord at half the heading change), as the camera's
inline Pose3 cameraMotionOfArc(const Pose3& T_bc, double distance, double yaw, double sideways = 0.0) {
  Pose3 M = arcMotion(distance, yaw);
  M.translation() += sideways * Vec3(-std::sin(yaw / 2), std::cos(yaw / 2), 0.0);
  return T_bc.inverse() * M * T_bc;
}

inline double baseYaw(const Pose3& T_bc, const Pose3& C) {
  const Pose3 M = T_bc * C * T_bc.inverse();
  return std::atan2(M(1, 0), M(0, 0));
}

inline PlanarPrior defaultPrior(const Pose3& T_bc) { return planarPriorOf(StereoOdometryParams{}, T_bc); }


}  // namespace vs_nav_perception::test
