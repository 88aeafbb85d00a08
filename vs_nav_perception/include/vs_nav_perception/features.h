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
FeatureType featureType(const std::string& name, int max_features = 1500);

}  // namespace vs_nav_perception
