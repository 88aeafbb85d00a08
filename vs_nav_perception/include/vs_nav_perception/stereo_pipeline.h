// The stereo odometry as the nodelet, stereo_odometry_offline and bench_vo run it: the front
// end (StereoOdometry), its trajectory (StereoTrajectory), the wheel odometry bridging the
// pairs the VO cannot be trusted on, and the heading source; and its parameters by the keys
// of config/stereo_odometry.yaml, named once for the nodelet's private parameters and the
// offline tool's --config. No ROS.
#pragma once

#include <memory>
#include <optional>
#include <set>
#include <string>

#include <opencv2/core.hpp>

#include "vs_nav_perception/pose_history.h"
#include "vs_nav_perception/stereo_odometry.h"
#include "vs_nav_perception/stereo_trajectory.h"

namespace vs_nav_perception {

struct StereoPipelineParams {
  StereoOdometryParams vo;
  StereoTrajectory::Params trajectory;
  bool bridge = true;    ///< untrusted pairs bridged by the wheel odometry (its poses given)
  bool heading = false;  ///< the heading of a heading source (its poses given)
};

/// Every parameter of the odometry by its key in config/stereo_odometry.yaml: `visit(key,
/// member)` for each (int, double or bool members).
template <class Visit>
void forEachParameter(StereoPipelineParams& p, Visit&& visit) {
  auto& v = p.vo;
  visit("features/bucket_cols", v.bucket_cols);
  visit("features/bucket_rows", v.bucket_rows);
  visit("features/per_bucket", v.features_per_bucket);
  visit("features/quality", v.feature_quality);
  visit("features/min_distance", v.feature_min_distance);
  visit("features/border", v.border);
  visit("tracking/window", v.klt_window);
  visit("tracking/levels", v.klt_levels);
  visit("tracking/stereo_levels", v.stereo_levels);
  visit("tracking/max_row_error", v.max_row_error);
  visit("tracking/min_disparity", v.min_disparity);
  visit("tracking/max_disparity", v.max_disparity);
  visit("tracking/circle_tolerance", v.circle_tolerance);
  visit("motion/ransac_iterations", v.ransac_iterations);
  visit("motion/inlier_threshold", v.inlier_threshold);
  visit("motion/gauss_newton_iterations", v.gauss_newton_iterations);
  visit("motion/min_inliers", v.min_inliers);
  visit("motion/min_inlier_ratio", v.min_inlier_ratio);
  visit("motion/max_speed", v.max_speed);
  visit("motion/max_turn_rate", v.max_turn_rate);
  visit("motion/max_dt", v.max_dt);
  visit("window/keys", v.window_keys);
  visit("window/gate", v.window_gate);
  visit("window/iterations", v.window_iterations);
  visit("key/min_inlier_ratio", v.key_min_inlier_ratio);
  visit("key/max_distance", v.key_max_distance);
  visit("key/max_angle", v.key_max_angle);
  visit("planar_prior/height_sigma", v.planar_height_sigma);
  visit("planar_prior/tilt_sigma", v.planar_tilt_sigma);
  visit("planar_prior/lateral_sigma", v.planar_lateral_sigma);
  auto& t = p.trajectory;
  visit("hold_time", t.hold_time);
  visit("velocity_noise", t.velocity_noise);
  visit("bridge_noise", t.bridge_noise);
  visit("bridge_calibration/enabled", t.calibrate_wheel);
  visit("bridge_calibration/memory", t.calibration.memory);
  visit("bridge_calibration/min_turn", t.calibration.min_turn);
  visit("bridge_calibration/min_distance", t.calibration.min_distance);
  visit("bridge_calibration/max_correction", t.calibration.max_correction);
  visit("heading_max_gap", t.heading_max_gap);
  visit("heading_gain", t.heading_gain);
  visit("two_d_mode", t.two_d_mode);
}

/// "" or every bad parameter, named.
std::string validate(const StereoPipelineParams& p);

/// The parameters of a yaml file in config/stereo_odometry.yaml's form (the nodelet's private
/// parameters) over `p`: "" or every problem (unreadable file, a value of the wrong type, an
/// unknown key), named. The nodelet's wiring keys (topics, frames, tf, pair offset) are
/// accepted and not used.
std::string loadStereoConfig(const std::string& yaml_file, StereoPipelineParams& p);

/// The nodelet's own keys of that yaml (its topics, frames, tf, pair offset): not the odometry's.
const std::set<std::string>& stereoNodeletKeys();

/// The poses of the wheel odometry and the heading source are kept from the start; the front
/// end is made once the camera and its mounting are known (`start`).
class StereoOdometryPipeline {
 public:
  /// Throws std::invalid_argument naming every bad parameter.
  explicit StereoOdometryPipeline(const StereoPipelineParams& p);

  /// The rectified pair and the left camera (optical) in base_link. Throws
  /// std::invalid_argument naming every camera problem (then not started).
  void start(const StereoCamera& camera, const Pose3& T_base_cam);
  bool started() const { return vo_ != nullptr; }

  /// base_link by the wheel odometry (bridging; its own odom frame), stamps in order.
  void addWheelPose(double stamp, const Pose3& T_odom_base) { wheel_.add(stamp, T_odom_base); }
  /// base_link by the heading source (e.g. the laser odometry), stamps in order.
  void addHeadingPose(double stamp, const Pose3& T_odom_base) { heading_.add(stamp, T_odom_base); }

  struct Output {
    StereoFrame frame;                ///< frame.refused: bad input, nothing changed
    StereoTrajectory::State state;    ///< the pose after this pair (the last one when refused)
    std::optional<StampedPose3> fix;  ///< the heading source's pose used, when there was one
  };
  /// One rectified pair (mono8) at `stamp`, with the wheel and heading poses known at it.
  /// Started only (std::logic_error otherwise).
  Output process(const cv::Mat& left, const cv::Mat& right, double stamp);

  const StereoPipelineParams& params() const { return p_; }
  /// Started only.
  const StereoOdometry& vo() const { return *vo_; }
  const StereoTrajectory& trajectory() const { return *trajectory_; }

 private:
  StereoPipelineParams p_;
  std::unique_ptr<StereoOdometry> vo_;
  std::unique_ptr<StereoTrajectory> trajectory_;
  PoseHistory wheel_, heading_;
};

}  // namespace vs_nav_perception
