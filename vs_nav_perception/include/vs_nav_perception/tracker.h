// ESM template tracking of the poster (thesis §1.6) with ViSP 3.5's
// vpTemplateTrackerSSDESM and the SL3 homography warp (the only one ESM accepts). No ROS.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "vs_nav_perception/camera.h"

namespace vs_nav_perception {

struct TrackerParams {
  int max_sample_points = 3000;   ///< template pixels used (the sampling step grows to keep to this)
  int pyramid_levels = 2;         ///< ESM coarse-to-fine levels
  int finest_level = 0;           ///< 0 = full resolution; 1 = stop at half (faster, ~1-2 px worse)
  double crop_margin = 0.6;       ///< ESM works on a window around the poster, this fraction of its
                                  ///< size larger on every side (ViSP filters its whole input image)
  int max_iterations = 30;        ///< ESM iterations per level
  double lambda = 0.001;          ///< ESM gain
  double max_residual = 40.0;     ///< grey levels, RMS intensity residual (above the template's own) that means lost
  double max_scale_change = 1.5;  ///< per frame, of the poster's image area (both ways)
  double min_area = 400.0;        ///< px², smaller: lost
  double margin = 0.25;           ///< fraction of the poster's size its corners may leave the image by
  double refresh_scale = 1.4;     ///< the template is re-taken from the current frame when the poster's
                                  ///< image grew or shrank by this linear factor since it was taken
};

std::string validate(const TrackerParams& p);

struct TrackResult {
  bool ok = false;
  std::string reason;           ///< why not, when not ok
  Mat3 G = Mat3::Identity();    ///< reference -> current, pixels
  Quad corners;                 ///< the reference region in the current image
  double residual = 0.0;        ///< RMS intensity residual above the template's own, grey levels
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

  /// The reference image (8-bit grey) the detector matches against. With it, a template
  /// re-taken while the poster's image is within refresh_scale of its size in the reference
  /// is the reference itself warped by the current G, not the current frame: tracking is
  /// then anchored to the reference and the drift of chained templates cannot build up in
  /// the final approach (where the goal pose is read from G). Empty: frames only.
  void setReference(const cv::Mat& reference);
  /// the current template is the reference (see setReference)
  bool anchored() const { return anchored_; }

  bool initialised() const;
  int refreshes() const { return refreshes_; }
  const Mat3& lastG() const { return G_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  TrackerParams params_;
  Quad reference_region_;
  Mat3 G_init_ = Mat3::Identity();  ///< reference -> template image
  Mat3 G_ = Mat3::Identity();       ///< reference -> last tracked image
  double last_area_ = 0.0;
  double template_area_ = 0.0;
  int crop_x_ = 0, crop_y_ = 0, crop_w_ = 0, crop_h_ = 0;  ///< ESM's window in the image
  int refreshes_ = 0;
  int width_ = 0, height_ = 0;
  cv::Mat reference_;
  bool anchored_ = false;
};

}  // namespace vs_nav_perception
