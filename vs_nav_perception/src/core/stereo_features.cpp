#include "vs_nav_perception/stereo_features.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace vs_nav_perception {

std::vector<cv::Point2f> detectBucketed(const cv::Mat& image, const StereoOdometryParams& p) {
  const int max_total = p.bucket_cols * p.bucket_rows * p.features_per_bucket;
  std::vector<cv::Point2f> all;
  cv::Mat mask = cv::Mat::zeros(image.size(), CV_8U);
  const int b = p.border;
  if (image.cols > 2 * b && image.rows > 2 * b) mask(cv::Rect(b, b, image.cols - 2 * b, image.rows - 2 * b)).setTo(255);
  cv::goodFeaturesToTrack(image, all, 8 * max_total, p.feature_quality, p.feature_min_distance, mask, 5);
  std::vector<int> count(static_cast<std::size_t>(p.bucket_cols * p.bucket_rows), 0);
  std::vector<cv::Point2f> out;
  out.reserve(static_cast<std::size_t>(max_total));
  for (const auto& q : all) {
    const int bx = std::min(p.bucket_cols - 1, static_cast<int>(q.x * p.bucket_cols / image.cols));
    const int by = std::min(p.bucket_rows - 1, static_cast<int>(q.y * p.bucket_rows / image.rows));
    int& k = count[static_cast<std::size_t>(by * p.bucket_cols + bx)];
    if (k < p.features_per_bucket) {
      ++k;
      out.push_back(q);
    }
  }
  return out;
}

bool stereoConstraintsHold(const StereoOdometryParams& p, const cv::Point2f& l, const cv::Point2f& r) {
  const double d = l.x - r.x;
  return std::abs(l.y - r.y) <= p.max_row_error && d >= p.min_disparity && d <= p.max_disparity;
}

bool insideImage(const cv::Mat& im, const cv::Point2f& q) { return q.x >= 0 && q.y >= 0 && q.x <= im.cols - 1 && q.y <= im.rows - 1; }

const cv::TermCriteria& trackingTermination() {
  static const cv::TermCriteria term(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
  return term;
}

std::vector<int> stereoLeg(const std::vector<cv::Mat>& pl, const std::vector<cv::Mat>& pr, const cv::Mat& right,
                           const std::vector<cv::Point2f>& pts, const StereoOdometryParams& p, float guess,
                           std::vector<cv::Point2f>& out) {
  out.resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) out[i] = cv::Point2f(std::max(0.0f, pts[i].x - guess), pts[i].y);
  std::vector<int> kept;
  if (pts.empty()) return kept;
  std::vector<uchar> st;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(pl, pr, pts, out, st, err, cv::Size(p.klt_window, p.klt_window), p.stereo_levels, trackingTermination(),
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (st[i] && insideImage(right, out[i]) && stereoConstraintsHold(p, pts[i], out[i])) kept.push_back(static_cast<int>(i));
  return kept;
}

std::vector<int> matchStereo(const cv::Mat& left, const cv::Mat& right, const std::vector<cv::Point2f>& points,
                             const StereoOdometryParams& p, float disparity_guess, std::vector<cv::Point2f>& right_points) {
  std::vector<cv::Mat> pl, pr;
  const cv::Size win(p.klt_window, p.klt_window);
  cv::buildOpticalFlowPyramid(left, pl, win, p.stereo_levels);
  cv::buildOpticalFlowPyramid(right, pr, win, p.stereo_levels);
  return stereoLeg(pl, pr, right, points, p, disparity_guess, right_points);
}

}  // namespace vs_nav_perception
