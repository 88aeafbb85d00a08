#include "vs_nav_perception/features.h"

#include <stdexcept>

namespace vs_nav_perception {

void FeatureType::compute(const cv::Mat& gray, const cv::Mat& mask, std::vector<cv::KeyPoint>& keypoints,
                          cv::Mat& descriptors) const {
  keypoints.clear();
  if (detector == extractor) {
    detector->detectAndCompute(gray, mask, keypoints, descriptors);
    return;
  }
  detector->detect(gray, keypoints, mask);
  extractor->compute(gray, keypoints, descriptors);
}

std::vector<std::string> featureNames() {
  return {"sift", "orb", "brisk", "akaze", "kaze", "mser_sift"};
}

FeatureType featureType(const std::string& name, int max_features) {
  FeatureType f;
  f.name = name;
  auto same = [&](cv::Ptr<cv::Feature2D> p, int norm) {
    f.detector = p;
    f.extractor = p;
    f.norm = norm;
  };
  if (name == "sift") same(cv::SIFT::create(max_features), cv::NORM_L2);
  else if (name == "orb") same(cv::ORB::create(max_features), cv::NORM_HAMMING);
  else if (name == "brisk") same(cv::BRISK::create(), cv::NORM_HAMMING);
  else if (name == "akaze") same(cv::AKAZE::create(), cv::NORM_HAMMING);
  else if (name == "kaze") same(cv::KAZE::create(), cv::NORM_L2);
  else if (name == "mser_sift") {
    f.detector = cv::MSER::create();
    f.extractor = cv::SIFT::create();
    f.norm = cv::NORM_L2;
  } else if (name == "surf" || name == "brief" || name == "freak") {
    throw std::invalid_argument(name + " is not available: it is in OpenCV's xfeatures2d, which Debian's OpenCV does not ship");
  } else {
    std::string known;
    for (const auto& n : featureNames()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown feature '" + name + "' (" + known + ")");
  }
  return f;
}

}  // namespace vs_nav_perception
