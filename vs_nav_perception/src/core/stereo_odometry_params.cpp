#include "vs_nav_perception/stereo_odometry_params.h"

#include <cmath>
#include <sstream>

namespace vs_nav_perception {

std::string validate(const StereoOdometryParams& p) {
  std::ostringstream os;
  if (p.bucket_cols < 1 || p.bucket_rows < 1 || p.features_per_bucket < 1) os << "buckets and features_per_bucket must be >= 1; ";
  if (!(p.feature_quality > 0 && p.feature_quality < 1)) os << "feature_quality must be in (0, 1); ";
  if (!(p.feature_min_distance >= 1)) os << "feature_min_distance must be >= 1 px; ";
  if (p.border < 0) os << "border must be >= 0 px; ";
  if (p.klt_window < 5 || p.klt_window % 2 == 0) os << "klt_window must be odd and >= 5 px; ";
  if (p.klt_levels < 0 || p.stereo_levels < 0 || p.klt_levels > 8 || p.stereo_levels > 8) os << "pyramid levels must be in [0, 8]; ";
  if (!(p.max_row_error > 0)) os << "max_row_error must be > 0 px; ";
  if (!(p.min_disparity > 0) || !(p.max_disparity > p.min_disparity)) os << "need 0 < min_disparity < max_disparity (px); ";
  if (!(p.circle_tolerance > 0)) os << "circle_tolerance must be > 0 px; ";
  if (p.ransac_iterations < 1 || p.gauss_newton_iterations < 1) os << "ransac_iterations and gauss_newton_iterations must be >= 1; ";
  if (!(p.inlier_threshold > 0)) os << "inlier_threshold must be > 0 px; ";
  if (p.min_inliers < 3) os << "min_inliers must be >= 3; ";
  if (!(p.min_inlier_ratio >= 0 && p.min_inlier_ratio <= 1)) os << "min_inlier_ratio must be in [0, 1]; ";
  if (!(p.max_speed > 0) || !(p.max_turn_rate > 0) || !(p.max_dt > 0)) os << "max_speed, max_turn_rate and max_dt must be > 0; ";
  if (!(p.planar_height_sigma >= 0 && p.planar_tilt_sigma >= 0 && p.planar_lateral_sigma >= 0) ||
      !std::isfinite(p.planar_height_sigma + p.planar_tilt_sigma + p.planar_lateral_sigma))
    os << "planar_height_sigma, planar_tilt_sigma and planar_lateral_sigma must be >= 0 (0 = off); ";
  if (p.window_keys < 1 || p.window_keys > 20) os << "window_keys must be in [1, 20] (1 = no windowed refinement); ";
  if (!(p.window_gate > 0)) os << "window_gate must be > 0 px; ";
  if (p.window_iterations < 1) os << "window_iterations must be >= 1; ";
  return os.str();
}

}  // namespace vs_nav_perception
