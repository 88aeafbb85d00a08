// The stereo odometry's parameters (features, tracking, motion fit, key pairs, prior, window).
#pragma once

#include <string>

namespace vs_nav_perception {

struct StereoOdometryParams {
  // features (bucketing spreads them over the image)
  int bucket_cols = 10, bucket_rows = 8;  ///< grid of buckets
  int features_per_bucket = 8;            ///< at most, strongest first
  double feature_quality = 0.002;         ///< Shi–Tomasi response, relative to the strongest
  double feature_min_distance = 8.0;      ///< px between features
  int border = 10;                        ///< px kept free at the image edges
  // tracking (pyramidal Lucas–Kanade on each leg of the circle)
  int klt_window = 11;                    ///< px, odd (larger windows bias the floor's perspective-distorted patches)
  int klt_levels = 3;                     ///< pyramid levels of the temporal legs
  int stereo_levels = 4;                  ///< ... and of the stereo legs (large disparities)
  double max_row_error = 1.0;             ///< px: |v_left - v_right| of a stereo match (rectified)
  double min_disparity = 0.5;             ///< px (beyond ~fx b / 0.5 m points carry no depth)
  double max_disparity = 128.0;           ///< px
  double circle_tolerance = 0.5;          ///< px: the circle must close this well (Fig. B.2)
  // motion (B.39)
  int ransac_iterations = 100;
  double inlier_threshold = 1.0;          ///< px: reprojection error in both images, each
  int gauss_newton_iterations = 10;
  int min_inliers = 20;                   ///< fewer: the frame is not trusted
  double min_inlier_ratio = 0.3;          ///< of the circle matches; fewer: not trusted
  double max_speed = 2.0;                 ///< m/s: faster is implausible (not trusted)
  double max_turn_rate = 3.0;             ///< rad/s
  double max_dt = 1.0;                    ///< s between pairs; longer: not trusted (tracking across a gap)
  // the key pair is renewed when, for the current pair, ...
  double key_min_inlier_ratio = 0.8;      ///< ... the inliers fall below this share of the first fit's against the key pair
  double key_max_distance = 0.4;          ///< m ... or it is this far from the key pair
  double key_max_angle = 0.25;            ///< rad ... or turned this much
  // the planar, non-holonomic prior on base_link's motion since the key pair (needs the
  // camera's mounting; any sigma 0 = that term off, all 0 = the 6-DoF fit of (B.39) alone)
  double planar_height_sigma = 0.005;     ///< m: base_link's vertical motion (a flat floor)
  double planar_tilt_sigma = 0.005;       ///< rad: its roll and pitch
  double planar_lateral_sigma = 0.002;    ///< m: its sideways offset from the arc (a differential drive)
  // the windowed refinement of each new key pair (ours): its pose fitted against the points
  // of the last window_keys key pairs (their poses held), the points refined with it
  int window_keys = 2;                    ///< key pairs (the previous one included) a new key pair is refined against; 1 = off
  double window_gate = 2.0;               ///< px: an older key pair's circle match is used when within this of the prediction (each image)
  int window_iterations = 10;             ///< Levenberg–Marquardt iterations of the refinement
  unsigned seed = 1;                      ///< RANSAC's generator
};

/// "" or every bad parameter, named.
std::string validate(const StereoOdometryParams& p);

}  // namespace vs_nav_perception
