// Target estimation while the poster is out of view (thesis §3.5.5): the plane's structure
// (n, d) from tracked homographies with the scale fixed by the measured motion (3.30), or
// from the known poster size (§3.5.5.1), and the homography recovered from the motion
// since the last good frame (3.31). Camera frames are optical (z forward, x right, y down);
// motions come from odometry as camera poses in a fixed frame (odom). No ROS.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vs_nav_perception/camera.h"
#include "vs_nav_perception/poster_model.h"

namespace vs_nav_perception {

/// A plane nᵀX = d (n unit, d > 0 for a plane in front of the camera).
struct Plane {
  Vec3 n = Vec3::UnitZ();
  double d = 1.0;
};

/// Expresses a plane given in frame A in frame B, for T_B_A (X_B = T_B_A X_A).
Plane transformPlane(const Plane& p, const Pose3& T_B_A);

/// The Euclidean homography (1.21) H = R + t nᵀ / d mapping points of the plane (given in
/// frame 1) from frame 1 to frame 2, with T_2_1 = (R, t).
Mat3 planarHomography(const Pose3& T_2_1, const Plane& plane_in_1);

/// Solutions of cv::decomposeHomographyMat for a normalized homography H_N (frame 1 ->
/// frame 2), each (R, t/d, n) with n in frame 1.
struct Decomposition {
  Mat3 R;
  Vec3 t_over_d;
  Vec3 n;
};
std::vector<Decomposition> decompose(const Mat3& H_N);

/// Picks the decomposition consistent with a vertical plane in front of the camera and with
/// the measured motion (R_meas, t_meas) from frame 1 to frame 2; fixes d by (3.30),
/// d = |t_meas| / |t/d|. Nothing when no solution is consistent.
std::optional<Plane> planeFromHomography(const Mat3& H_N, const Pose3& T_2_1_measured, double max_angle_error,
                                         double max_vertical_tilt);

/// The plane (n, d) in frame 1 from a homography H_N (frame 1 -> 2, any scale) and the
/// measured motion T_2_1 = (R, t): the linear least-squares solution of
/// s H_N = R + t mᵀ with m = n / d (3.30's scale fixing, with the measured rotation too);
/// `vertical` constrains n_y = 0 (a vertical poster, a horizontal camera). Nothing when the
/// motion is too small or the solution is not a plane in front of the camera.
std::optional<Plane> planeFromMotion(const Mat3& H_N, const Pose3& T_2_1, bool vertical);

/// §3.5.5.1: the plane of a poster of known shape (its printed size, or as measured) from
/// its four corners (pixels, image order TL, TR, BR, BL) by PnP.
std::optional<Plane> planeFromModel(const Quad& corners, const Intrinsics& K, const PosterModel& model);

enum class PlaneFrom { kMotion, kDecomposition };

/// The doubt of an estimated poster (§3.5.5 with its uncertainty): the 1-sigma of its centre
/// (horizontal, in odom) seen from the camera now, from the scale's relative sigma (along the
/// line of sight of the last tracked frame, where a wrong distance moves it) and from the
/// motion's uncertainty since then (the variances of the position and of the heading the
/// odometry accumulated: a heading error moves it by D_now per radian).
struct EstimateDoubt {
  double position_sigma = 0.0;  ///< m, the largest axis
  double bearing_sigma = 0.0;   ///< rad, seen from the camera now
};
EstimateDoubt estimateDoubt(const Vec3& poster_centre_odom, const Pose3& T_odom_cam_last, const Pose3& T_odom_cam_now,
                            double scale_sigma, double motion_var_xy, double motion_var_yaw);

struct EstimatorParams {
  PlaneFrom plane_from = PlaneFrom::kMotion;  ///< least squares with the measured motion, or the decomposition
  double min_baseline = 0.25;     ///< m of camera motion between the two frames of a plane estimate
  double max_angle_error = 0.15;  ///< rad between the decomposition's motion and the measured one
  double max_vertical_tilt = 0.2; ///< rad: the plane's normal must be this close to horizontal
  int max_estimates = 20;         ///< plane estimates averaged (a sliding window)
};

std::string validate(const EstimatorParams& p);

/// Remembers the tracked frames (homography reference -> frame and camera pose in odom),
/// estimates the poster's plane in odom, and recovers the homography for a camera pose
/// while the poster is out of view.
class TargetEstimator {
 public:
  TargetEstimator(const Intrinsics& K, const EstimatorParams& params);

  /// A frame in which the poster was tracked: G (reference -> frame, pixels) and the
  /// camera's pose in odom at that frame.
  void addTrackedFrame(const Mat3& G, const Pose3& T_odom_cam);

  /// A frame in which the poster was tracked, remembered for `predict` alone (no plane
  /// estimate from it: with a poster model the plane comes from setPlaneFromModel).
  void setLastTrackedFrame(const Mat3& G, const Pose3& T_odom_cam);

  /// Sets the plane from the poster's corners and its model (size given or measured).
  bool setPlaneFromModel(const Quad& corners, const Pose3& T_odom_cam, const PosterModel& model);

  bool planeKnown() const { return n_estimates_ > 0; }
  Plane planeInOdom() const;
  /// The plane in the camera frame at T_odom_cam.
  Plane planeInCamera(const Pose3& T_odom_cam) const;
  int estimates() const { return n_estimates_; }

  struct Prediction {
    bool valid = false;         ///< a tracked frame and the plane are known
    bool behind = false;        ///< a corner's depth <= 0: the plane is behind the camera
    Mat3 G = Mat3::Identity();  ///< reference -> now, pixels (3.31) composed with the last good frame
    Mat3 H_N = Mat3::Identity();
    Quad corners;               ///< the reference region's corners now (meaningless if behind)
    std::vector<double> depths; ///< of the corners in the current camera, relative (sign matters)
  };
  /// (3.31): H_lost = R + t nᵀ / d from the last good frame to a camera at T_odom_cam.
  Prediction predict(const Pose3& T_odom_cam, const Quad& reference_region) const;

  void reset();
  bool hasTrackedFrame() const { return have_last_; }

 private:
  Intrinsics K_;
  EstimatorParams params_;
  // last good frame
  bool have_last_ = false;
  Mat3 G_last_ = Mat3::Identity();
  Pose3 T_last_ = Pose3::Identity();
  // base frame of the next plane estimate (far enough from the current one)
  bool have_base_ = false;
  Mat3 G_base_ = Mat3::Identity();
  Pose3 T_base_ = Pose3::Identity();
  // running mean of the plane in odom (n summed, then normalised; d averaged)
  std::vector<Plane> estimates_;
  int n_estimates_ = 0;
};

}  // namespace vs_nav_perception
