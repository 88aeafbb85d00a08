#include "vs_nav_perception/features.h"

#include <algorithm>
#include <stdexcept>

namespace vs_nav_perception {

void FeatureType::compute(const cv::Mat& gray, const cv::Mat& mask, std::vector<cv::KeyPoint>& keypoints,
                          cv::Mat& descriptors) const {
  keypoints.clear();
  if (grid > 0 && uncapped) {
    uncapped->detect(gray, keypoints, mask);
    keypoints = spreadKeypoints(std::move(keypoints), gray.size(), grid, max_features);
    extractor->compute(gray, keypoints, descriptors);
    return;
  }
  if (detector == extractor) {
    detector->detectAndCompute(gray, mask, keypoints, descriptors);
    return;
  }
  detector->detect(gray, keypoints, mask);
  extractor->compute(gray, keypoints, descriptors);
}

std::vector<cv::KeyPoint> spreadKeypoints(std::vector<cv::KeyPoint> keypoints, cv::Size size, int grid, int max) {
  if (grid <= 0 || max <= 0 || static_cast<int>(keypoints.size()) <= max) return keypoints;
  std::stable_sort(keypoints.begin(), keypoints.end(),
                   [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
  const int share = std::max(1, max / (grid * grid));
  std::vector<int> taken(grid * grid, 0);
  std::vector<char> kept(keypoints.size(), 0);
  int n = 0;
  for (std::size_t i = 0; i < keypoints.size() && n < max; ++i) {
    const int cx = std::clamp(int(keypoints[i].pt.x * grid / std::max(1, size.width)), 0, grid - 1);
    const int cy = std::clamp(int(keypoints[i].pt.y * grid / std::max(1, size.height)), 0, grid - 1);
    if (taken[cy * grid + cx] < share) ++taken[cy * grid + cx], kept[i] = 1, ++n;
  }
  for (std::size_t i = 0; i < keypoints.size() && n < max; ++i)
    if (!kept[i]) kept[i] = 1, ++n;
  std::vector<cv::KeyPoint> out;
  out.reserve(n);
  for (std::size_t i = 0; i < keypoints.size(); ++i)
    if (kept[i]) out.push_back(keypoints[i]);
  return out;
}

std::vector<std::string> featureNames() {
  return {"sift", "orb", "brisk", "akaze", "kaze", "mser_sift"};
}

FeatureType featureType(const std::string& name, int max_features, int grid) {
  FeatureType f;
  f.name = name;
  f.max_features = max_features;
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
  if (grid > 0 && max_features > 0 && (name == "sift" || name == "orb")) {
    f.grid = grid;
    // every keypoint (ORB: ten times the cap; it needs one), the grid chooses
    f.uncapped = name == "sift" ? cv::Ptr<cv::FeatureDetector>(cv::SIFT::create(0))
                                : cv::Ptr<cv::FeatureDetector>(cv::ORB::create(10 * max_features));
  }
  return f;
}

}  // namespace vs_nav_perception
