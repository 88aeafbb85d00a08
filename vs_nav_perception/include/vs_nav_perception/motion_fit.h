// The motion of the left camera between two pairs from circle matches: RANSAC over minimal
// sets of 3 and Gauss–Newton on (B.39), with the planar prior of a wheeled robot.
#pragma once

#include <random>
#include <vector>

#include "vs_nav_perception/pose3.h"
#include "vs_nav_perception/stereo_camera.h"
#include "vs_nav_perception/stereo_odometry_params.h"

namespace vs_nav_perception {

/// One matched circle: the feature in the four images (px), "prev" being the pair the
/// points are triangulated in (the key pair).
struct CircleMatch {
  Vec2 left_prev, right_prev, right_cur, left_cur;
};

/// The motion of the left camera between two pairs, fitted on circle matches.
struct MotionFit {
  bool ok = false;
  Pose3 T_prev_cur = Pose3::Identity();  ///< the current left camera in the earlier one
  /// of (δt, δω) (m, rad): t' = t + δt, R' = exp(δω) R of T_prev_cur, axes of the earlier
  /// camera; σ² (JᵀJ)⁻¹ with σ² the residual variance over the inliers
  Mat6 covariance = Mat6::Identity();
  std::vector<int> inliers;              ///< indices into the matches
  double rms = 0.0;                      ///< px over the inliers' 4 coordinates
};

/// What a wheeled robot's camera cannot do between two pairs: base_link (the camera's
/// mounting `T_base_cam`) moves on the floor, without height change or tilt, and along the
/// arc of its heading change (no sideways slip). Facing a single wall with few features the
/// 6-DoF fit trades a yaw for a sideways shift (both move the image alike); the prior
/// settles that trade. Residuals, each over its sigma, for base_link's motion M = T_bc C T_bc⁻¹
/// (C the camera's), θ its yaw:
///   r_h = M_t,z,  r_roll = M_R(1,2),  r_pitch = M_R(0,2),  r_lat = −sin(θ/2) M_t,x + cos(θ/2) M_t,y
struct PlanarPrior {
  Pose3 T_base_cam = Pose3::Identity();
  double height_sigma = 0.0;   ///< m, 0 = off
  double tilt_sigma = 0.0;     ///< rad, 0 = off
  double lateral_sigma = 0.0;  ///< m, 0 = off
  bool active() const { return height_sigma > 0 || tilt_sigma > 0 || lateral_sigma > 0; }
  /// the residuals (each over its sigma; 0 for a term that is off) of the camera motion C
  Eigen::Vector4d residuals(const Pose3& C) const;
};

/// The prior of the parameters' planar_* terms for the camera mounted at `T_base_cam`.
PlanarPrior planarPriorOf(const StereoOdometryParams& p, const Pose3& T_base_cam);

/// RANSAC on minimal sets of 3 matches, each fitted by Gauss–Newton from no motion; then
/// Gauss–Newton on all inliers of the best set (twice, re-selecting the inliers; the second
/// time with `prior` when given, weighed against the first fit's pixel residuals).
MotionFit estimateMotion(const StereoCamera& c, const std::vector<CircleMatch>& matches, const StereoOdometryParams& p,
                         std::mt19937& rng, const PlanarPrior* prior = nullptr);

/// Gauss–Newton on (B.39) from `T_prev_cur`: the points X (previous left camera frame) seen
/// at `left` / `right` (px) in the current pair; with `prior`, its residuals times
/// `pixel_sigma` (px) join the sum. Returns false when the normal equations are singular or a
/// point goes behind the camera. `sse`: the image residuals' alone.
bool refineMotion(const StereoCamera& c, const std::vector<Vec3>& X, const std::vector<Vec2>& left,
                  const std::vector<Vec2>& right, int iterations, Pose3& T_prev_cur, Mat6* JtJ = nullptr,
                  double* sse = nullptr, const PlanarPrior* prior = nullptr, double pixel_sigma = 1.0);

}  // namespace vs_nav_perception
