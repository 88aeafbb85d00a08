// Homography estimation for planar landmark detection: the constrained 2-point solver of
// thesis (1.38)-(1.46) for a camera moving in a horizontal plane looking at a vertical
// plane, the ordinary 4-point one, and RANSAC with the adaptive iteration count (1.37).
// No ROS.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vs_nav_perception/camera.h"

namespace vs_nav_perception {

/// (1.45)-(1.46): H_N = [[h11,0,h13],[0,h22,0],[h31,0,h33]] from N >= 2 matches of
/// normalized points x1 -> x2, as the null vector of the 2N x 5 system (SVD). Returns false
/// when the system is degenerate.
bool constrainedHomography(const std::vector<Vec2>& x1, const std::vector<Vec2>& x2, Mat3& H_N);

/// Ordinary homography (DLT, 8 unknowns) from N >= 4 matches, any coordinates.
bool generalHomography(const std::vector<Vec2>& x1, const std::vector<Vec2>& x2, Mat3& H);

enum class HomographyMethod {
  kTwoPoint,   ///< constrained model, 2 matches per hypothesis (ours)
  kFourPoint,  ///< ordinary model, cv::findHomography's RANSAC
  kFourPointLoop,  ///< ordinary model in the same RANSAC loop as kTwoPoint (for comparisons)
};
HomographyMethod parseMethod(const std::string& s, bool* ok = nullptr);

struct RansacParams {
  HomographyMethod method = HomographyMethod::kTwoPoint;
  int max_iterations = 2000;   ///< hypothesis budget
  double confidence = 0.995;   ///< p of (1.37)
  double threshold = 3.0;      ///< px, transfer error for an inlier
  std::uint64_t seed = 1;
};

struct HomographyResult {
  bool found = false;
  Mat3 G = Mat3::Identity();    ///< pixels, reference -> current (1.29)
  Mat3 H_N = Mat3::Identity();  ///< normalized coordinates (1.24); for 4-point: K⁻¹ G K
  std::vector<char> inlier;     ///< per match
  int inliers = 0;
  int hypotheses = 0;           ///< minimal-set models tried (kFourPoint: OpenCV's adaptive count, estimated)
  int first_success = -1;       ///< hypothesis index at which the final consensus was first reached
};

/// RANSAC over pixel matches m1 (reference) -> m2 (current) with intrinsics K (the same
/// camera took both images). Adaptive count k = log(1-p) / log(1-w^n) (the thesis's
/// (1.37) with its logarithm restored), then least squares on all inliers.
HomographyResult estimateHomography(const std::vector<Vec2>& m1, const std::vector<Vec2>& m2, const Intrinsics& K,
                                    const RansacParams& params);

}  // namespace vs_nav_perception
