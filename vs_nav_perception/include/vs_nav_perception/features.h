// The local features of the thesis's study (§1.5.1–1.5.2: SIFT, SURF, MSER, BRIEF, BRISK,
// ORB, FREAK) and OpenCV's newer ones, each with the matching its descriptor needs. No ROS.
#pragma once

#include <string>
#include <vector>

#include <opencv2/features2d.hpp>

namespace vs_nav_perception {

struct FeatureType {
  std::string name;
  cv::Ptr<cv::FeatureDetector> detector;
  cv::Ptr<cv::DescriptorExtractor> extractor;
  int norm = cv::NORM_L2;  ///< NORM_L2 (float descriptors) or NORM_HAMMING (binary)
  /// The cap spread over the image: `grid` x `grid` cells, each keeping its strongest
  /// max_features / grid² before the strongest of the rest fill the cap (0: the strongest
  /// overall). A busy background then cannot take every keypoint from a poster of low
  /// contrast. SIFT and ORB only (the features with a cap).
  int grid = 0;
  int max_features = 0;
  cv::Ptr<cv::FeatureDetector> uncapped;  ///< the detector without its cap, for the grid

  /// Keypoints and descriptors of a grey image within `mask` (empty: everywhere).
  void compute(const cv::Mat& gray, const cv::Mat& mask, std::vector<cv::KeyPoint>& keypoints,
               cv::Mat& descriptors) const;
};

/// The names featureType() takes: sift, orb (FAST + rotated BRIEF), brisk, akaze, kaze,
/// mser_sift (MSER regions described by SIFT). SURF, BRIEF and FREAK live in OpenCV's
/// xfeatures2d, which Debian's OpenCV does not ship.
std::vector<std::string> featureNames();

/// `max_features`: a cap where the detector has one (SIFT, ORB). Throws std::invalid_argument
/// naming the known features (and saying so for surf, brief, freak).
FeatureType featureType(const std::string& name, int max_features = 1500, int grid = 0);

/// At most `max` of `keypoints`, the strongest of each of `grid` x `grid` cells of an image
/// of `size` first (an equal share each), then the strongest of the rest.
std::vector<cv::KeyPoint> spreadKeypoints(std::vector<cv::KeyPoint> keypoints, cv::Size size, int grid, int max);

}  // namespace vs_nav_perception
