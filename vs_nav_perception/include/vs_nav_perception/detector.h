// Planar landmark detection (thesis §1.5): SIFT keypoints of a reference image of the
// poster, 2-NN matching with the ratio test, and the constrained 2-point (or ordinary
// 4-point) RANSAC homography; a detection is accepted only when it is geometrically sane.
// No ROS.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "vs_nav_perception/camera.h"
#include "vs_nav_perception/esm.h"
#include "vs_nav_perception/features.h"
#include "vs_nav_perception/homography.h"

namespace vs_nav_perception {

struct DetectorParams {
  std::string feature = "sift";  ///< the local feature (features.h: sift, orb, akaze, ...)
  int max_features = 1500;      ///< keypoints kept per image (strongest; SIFT and ORB)
  int keypoint_grid = 0;        ///< the cap spread over grid x grid cells (features.h); 0: the strongest overall
  double ratio = 0.8;           ///< Lowe's ratio test on the two nearest neighbours
  RansacParams ransac;          ///< method 2pt (default) or 4pt, budget, threshold (px)
  int min_inliers = 8;          ///< a detection on this many inliers stands on them alone
  /// fewer than min_inliers but at least this many: found only when the poster's appearance
  /// confirms it (min_ncc); = min_inliers: never
  int verified_min_inliers = 5;
  double min_ncc = 0.5;         ///< ZNCC of the image warped back by G with the reference region (appearance.h)
  /// a found detection's G refined by ESM against the reference region (esm.h): sub-pixel
  /// corners where the keypoints are imprecise (low contrast, blur); kept only if ESM moved
  /// no corner further than refine_max_shift and the appearance's NCC did not drop
  bool refine = true;
  /// search the image at half resolution first (a quarter of the features' cost: a near
  /// poster), the full image only when that finds nothing; needs refine
  bool coarse_first = true;
  double refine_max_shift = 0.25;  ///< of the poster's size in the image (the square root of its area)
  double min_area = 400.0;      ///< px², smallest accepted image of the poster
  double max_extent = 3.0;      ///< corners may lie this many image sizes outside the image
};

std::string validate(const DetectorParams& p);

struct Detection {
  bool found = false;
  std::string reason;           ///< why not, when not found
  Mat3 G = Mat3::Identity();    ///< reference -> current, pixels
  Mat3 H_N = Mat3::Identity();  ///< normalized coordinates
  Quad corners;                 ///< the reference region's corners in the current image
  int keypoints = 0, matches = 0, inliers = 0, hypotheses = 0;
  double ncc = -1.0;            ///< the appearance's ZNCC where G passed the geometric checks (-1: not computed)
  bool verified = false;        ///< found on fewer than min_inliers, the appearance confirming
  bool candidate = false;       ///< G passed the geometric checks (found or not)
  bool refined = false;         ///< G is ESM's refinement of the RANSAC homography
  bool at_half_resolution = false;  ///< this result is the half-resolution search's (coarse_first); keypoints are its
  double refine_shift = 0.0;    ///< px, the largest corner motion ESM made (refined or refused)
  double ms_features = 0, ms_matching = 0, ms_ransac = 0, ms_refine = 0, ms_total = 0;
};

class LandmarkDetector {
 public:
  /// `reference`: the image taken at the goal (any 8-bit; converted to grey); `region`: the
  /// poster's four corners in it (empty = the whole image). Throws std::invalid_argument
  /// with the reason (bad parameters, empty image, a region outside the image, too few
  /// features in the region).
  LandmarkDetector(const cv::Mat& reference, const Quad& region, const DetectorParams& params);

  /// Detects the poster in `image` (8-bit grey or BGR) seen by a camera with intrinsics K
  /// (the reference is assumed taken with the same camera).
  Detection detect(const cv::Mat& image, const Intrinsics& K) const;

  const Quad& region() const { return region_; }
  int referenceKeypoints() const { return static_cast<int>(ref_keypoints_.size()); }
  const DetectorParams& params() const { return params_; }

  /// SIFT on `image` and ratio-test matches to the reference (reference and image pixels).
  /// Returns the number of keypoints found in the image.
  int match(const cv::Mat& gray, std::vector<Vec2>& ref_pts, std::vector<Vec2>& cur_pts) const;

  /// Detection of precomputed matches only (the RANSAC and the sanity checks), for tests
  /// and benchmarks with synthetic matches; without the image, a candidate on fewer than
  /// min_inliers is not found (its appearance cannot be checked).
  Detection fromMatches(const std::vector<Vec2>& ref_pts, const std::vector<Vec2>& cur_pts, const Intrinsics& K,
                        int width, int height) const;

 private:
  DetectorParams params_;
  Quad region_;
  FeatureType feature_;
  std::vector<cv::KeyPoint> ref_keypoints_;
  cv::Mat ref_descriptors_;
  cv::Mat ref_gray_;
  EsmTemplate esm_template_;  ///< the reference region, for the refinement
  cv::Ptr<cv::DescriptorMatcher> matcher_;

  int match(const cv::Mat& gray, std::vector<Vec2>& ref_pts, std::vector<Vec2>& cur_pts,
            std::chrono::steady_clock::time_point* features_done) const;
  void refine(const cv::Mat& gray, const Intrinsics& K, Detection& d) const;
  /// matches the features of `features_image` (`gray` shrunk by `scale`), RANSAC, checks, refinement on `gray`
  Detection detectOn(const cv::Mat& gray, const cv::Mat& features_image, double scale, const Intrinsics& K,
                     std::chrono::steady_clock::time_point t0) const;
};

/// Grey 8-bit copy of an 8-bit image (mono, BGR or BGRA); empty if not 8-bit.
cv::Mat toGray(const cv::Mat& image);

}  // namespace vs_nav_perception
