// Efficient second-order minimisation (ESM, thesis §1.6, (1.47)-(1.54)) of the intensity
// difference between a planar template and an image, over the SL(3) homography group, with
// an optional gain and bias of the lighting. Written for vs_nav's tracker and the detector's
// refinement: the template's samples, their gradients and Jacobians are computed once, when
// the template is taken, on a pyramid of it; each alignment then samples only the image, in
// a window around the predicted region, coarse to fine, at the template level whose
// resolution matches the poster's size in the image. No ROS.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vs_nav_perception/camera.h"

namespace vs_nav_perception {

struct EsmParams {
  int levels = 3;              ///< image pyramid levels the alignment runs through, coarse to fine
  int finest_level = 0;        ///< the alignment stops at this level (0 = full resolution)
  int max_iterations = 30;     ///< per level
  double min_step = 0.02;      ///< px at the level: a step that moves no corner further ends the level
  double damping = 0.001;      ///< Levenberg-Marquardt: the normal matrix's diagonal times (1 + damping)
  double huber = 20.0;         ///< grey levels, residuals beyond it are down-weighted (occlusion); 0 = plain least squares
  bool photometric = true;     ///< estimate a gain and a bias of the image's intensity too
  double window_margin = 0.5;  ///< the image is read in the predicted region's box grown by this fraction of its size
};

std::string validate(const EsmParams& p);

struct EsmResult {
  bool ok = false;             ///< a finite homography came out (not necessarily a good one: check residual)
  bool converged = false;      ///< the last level ended on a small step, not on max_iterations
  std::string reason;          ///< why not ok
  Mat3 H = Mat3::Identity();   ///< template image -> image, pixels
  double residual = 0.0;       ///< RMS intensity difference after the gain and bias, grey levels
  double gain = 1.0, bias = 0.0;
  double visible = 0.0;        ///< share of the template's samples inside the image at the finest level
  int iterations = 0;          ///< over all levels
};

/// A planar template: the pixels of `region` in an 8-bit grey image, sampled on a pyramid.
class EsmTemplate {
 public:
  /// `max_samples`: per pyramid level, the sampling step grows to keep to it; `levels`:
  /// template pyramid depth (more lets the poster be tracked smaller than it was taken).
  bool build(const cv::Mat& image, const Quad& region, int max_samples, int levels, std::string* reason = nullptr);
  bool empty() const { return levels_.empty(); }
  const Quad& region() const { return region_; }
  int samples(int level = 0) const { return level < int(levels_.size()) ? int(levels_[level].size()) : 0; }

  /// Aligns the template with `image` (8-bit grey) from H0 (template image -> image, px).
  EsmResult align(const cv::Mat& image, const Mat3& H0, const EsmParams& p) const;

 private:
  struct Sample {
    float xn, yn;   ///< normalised template coordinates
    float T;        ///< intensity
    float gx, gy;   ///< template gradient in normalised coordinates
  };
  std::vector<std::vector<Sample>> levels_;  ///< level k: the template at 2^-k resolution
  Quad region_;
  Mat3 N_ = Mat3::Identity();                 ///< template pixels -> normalised coordinates
};

}  // namespace vs_nav_perception
