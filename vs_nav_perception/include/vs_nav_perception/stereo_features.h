// The stereo odometry's features: bucketed Shi–Tomasi corners and the stereo legs along the
// rows (pyramidal Lucas–Kanade), with the constraints a rectified match must meet.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "vs_nav_perception/stereo_odometry_params.h"

namespace vs_nav_perception {

/// The stereo legs' matcher on its own: each left point (px) tracked into the right image
/// along its row (pyramidal Lucas–Kanade from `disparity_guess` px), kept when the row and
/// disparity constraints hold. Returns the indices kept; `right` gets every point's match.
std::vector<int> matchStereo(const cv::Mat& left, const cv::Mat& right, const std::vector<cv::Point2f>& points,
                             const StereoOdometryParams& p, float disparity_guess, std::vector<cv::Point2f>& right_points);

/// Shi–Tomasi corners of `image`, strongest first, at most features_per_bucket in each of
/// the bucket_cols × bucket_rows buckets, none within `border` px of the edges.
std::vector<cv::Point2f> detectBucketed(const cv::Mat& image, const StereoOdometryParams& p);

/// The stereo leg on pyramids already built (max(klt_levels, stereo_levels) deep): as
/// matchStereo; `right` is the right image (for the bounds).
std::vector<int> stereoLeg(const std::vector<cv::Mat>& pyr_left, const std::vector<cv::Mat>& pyr_right,
                           const cv::Mat& right, const std::vector<cv::Point2f>& points, const StereoOdometryParams& p,
                           float disparity_guess, std::vector<cv::Point2f>& right_points);

/// A rectified match: rows within max_row_error, disparity within [min, max]_disparity.
bool stereoConstraintsHold(const StereoOdometryParams& p, const cv::Point2f& left, const cv::Point2f& right);

/// q within the image (sub-pixel, up to the last pixel's centre).
bool insideImage(const cv::Mat& image, const cv::Point2f& q);

/// Lucas–Kanade's stopping rule on every leg of the circle.
const cv::TermCriteria& trackingTermination();

}  // namespace vs_nav_perception
