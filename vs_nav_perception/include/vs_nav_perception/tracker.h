// ESM template tracking of the poster (thesis §1.6): esm.h's SL(3) alignment frame to frame,
// anchored to the reference where it can be, with the checks that say "lost". No ROS.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "vs_nav_perception/camera.h"
#include "vs_nav_perception/esm.h"

namespace vs_nav_perception {

struct TrackerParams {
  int max_sample_points = 3000;   ///< template pixels used per pyramid level (the sampling step grows to keep to this)
  int pyramid_levels = 3;         ///< coarse-to-fine levels of the image
  int finest_level = 0;           ///< 0 = full resolution; 1 = stop at half (faster, less precise)
  double crop_margin = 0.5;       ///< ESM reads the image in the predicted poster's box grown by this fraction of its size
  int max_iterations = 30;        ///< ESM iterations per level
  double damping = 0.001;         ///< Levenberg-Marquardt damping of ESM's normal equations
  double huber = 20.0;            ///< grey levels: residuals beyond it are down-weighted (a passer-by in front); 0 = off
  bool photometric = true;        ///< estimate the lighting's gain and bias with the homography (auto-exposure)
  double max_residual = 40.0;     ///< grey levels, RMS intensity residual that means lost
  double max_scale_change = 1.5;  ///< per frame, of the poster's image area (both ways)
  double min_area = 400.0;        ///< px², smaller: lost
  double margin = 0.25;           ///< fraction of the poster's size its corners may leave the image by
  double refresh_scale = 1.4;     ///< a frame template is re-taken when the poster's image grew by this linear
                                  ///< factor since it was taken (smaller images use the template's pyramid)
};

std::string validate(const TrackerParams& p);

struct TrackResult {
  bool ok = false;
  std::string reason;           ///< why not, when not ok
  Mat3 G = Mat3::Identity();    ///< reference -> current, pixels
  Quad corners;                 ///< the reference region in the current image
  double residual = 0.0;        ///< RMS intensity residual after the lighting's gain and bias, grey levels
  int iterations = 0;
  double ms = 0.0;
};

class PlanarTracker {
 public:
  explicit PlanarTracker(const TrackerParams& params);
  ~PlanarTracker();
  PlanarTracker(const PlanarTracker&) = delete;
  PlanarTracker& operator=(const PlanarTracker&) = delete;

  /// Starts tracking from a detection: the template is the poster's region `corners` in
  /// `image` (8-bit grey), and `G` (reference -> this image) is remembered so that every
  /// tracked frame reports reference -> current. False (with a reason) if the region is
  /// unusable (degenerate, too small, outside the image).
  bool init(const cv::Mat& image, const Quad& reference_region, const Mat3& G, std::string* reason = nullptr);

  /// Tracks into the next frame (8-bit grey, the same size). On failure the tracker must be
  /// re-initialised.
  TrackResult track(const cv::Mat& image);

  /// The reference image (8-bit grey) the detector matches against. With it, the template is
  /// the reference itself (at the level of its pyramid that matches the poster's size)
  /// wherever the poster's image is not larger than refresh_scale times its size in the
  /// reference: tracking is anchored and the drift of chained frame templates cannot build
  /// up on the approach (where the goal pose is read from G). Empty: frames only.
  void setReference(const cv::Mat& reference);
  /// the current template is the reference (see setReference)
  bool anchored() const { return anchored_; }

  bool initialised() const;
  int refreshes() const { return refreshes_; }
  const Mat3& lastG() const { return G_; }

 private:
  bool take(const cv::Mat& image, const Quad& region, std::string* reason);
  /// the reference as the template, when the poster's image (area, px²) is not too large for it
  bool anchor(double area);
  EsmParams esm_;
  EsmTemplate template_;
  TrackerParams params_;
  Quad reference_region_;
  Mat3 G_init_ = Mat3::Identity();  ///< reference -> template image
  Mat3 G_ = Mat3::Identity();       ///< reference -> last tracked image
  Mat3 H_ = Mat3::Identity();       ///< template image -> last tracked image
  bool initialised_ = false;
  double last_area_ = 0.0;
  double template_area_ = 0.0;
  int refreshes_ = 0;
  int width_ = 0, height_ = 0;
  cv::Mat reference_;
  bool anchored_ = false;
};

}  // namespace vs_nav_perception
