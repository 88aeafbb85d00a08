// Which size of the poster the target estimation uses, and why. The size is the goal's
// (its printed width and height, when the user gives it); either way it is measured from
// the motion while the poster is tracked (poster_structure.h): a given size that `persist`
// measurements in a row contradict is reported and replaced by the measured scale (and given
// back if as many agree again later), and without a given size the measured one is used as
// soon as it is precise enough. The scale is the height's: with a level camera and vertical
// sides it does not depend on the poster's azimuth, and it is what fixes PnP's distances.
// No ROS.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vs_nav_perception/poster_structure.h"

namespace vs_nav_perception {

struct PosterSizeParams {
  PosterStructureParams structure;
  double tolerance = 0.2;     ///< relative: a given size this far from the measured one is replaced
  double max_sigma = 0.05;    ///< relative 1-sigma a measurement needs before it is used
  double given_sigma = 0.04;  ///< relative 1-sigma of the distances PnP gives with a given size
  /// consecutive measurements (views view_spacing apart) that must agree before a given size
  /// is replaced, or given back
  int persist = 5;
  /// px: only views with all four corners this far inside the image are measured (ESM
  /// extrapolates corners outside it, and the frames before a loss are the worst tracked)
  double view_margin = 5.0;
};

std::string validate(const PosterSizeParams& p);

enum class SizeSource {
  kUnknown = 0,    ///< none given, not measured yet
  kGiven = 1,      ///< the goal's, not contradicted
  kMeasured = 2,   ///< none given: measured from the motion
  kCorrected = 3,  ///< given, contradicted by the measurement: its shape at the measured scale
};
const char* toString(SizeSource s);

class PosterSize {
 public:
  /// `given`: the printed width and height (m), if the goal says.
  PosterSize(const std::optional<Vec2>& given, const PosterSizeParams& p);

  /// A tracked view (corners normalized, TL TR BR BL; the camera's pose in odom). Returns a
  /// sentence when the size in use changes for a reason a user must hear (first measured,
  /// a given size contradicted), "" otherwise.
  std::string addView(const std::vector<Vec2>& corners, const Pose3& T_odom_cam);

  /// The model the estimation fits (nothing while unknown).
  const std::optional<PosterModel>& model() const { return model_; }
  SizeSource source() const { return source_; }
  /// Relative 1-sigma of the model's scale (1 while unknown).
  double scaleSigma() const { return sigma_; }
  const std::optional<Vec2>& given() const { return given_; }
  const PosterMeasurement& lastMeasurement() const { return last_; }

 private:
  PosterSizeParams p_;
  std::optional<Vec2> given_;
  PosterStructure structure_;
  std::optional<PosterModel> model_;
  SizeSource source_ = SizeSource::kUnknown;
  double sigma_ = 1.0;
  PosterMeasurement last_;
  int mismatches_ = 0, agreements_ = 0;  ///< consecutive measurements off / within tolerance / 2
};

}  // namespace vs_nav_perception
