// The poster's metric geometry from its tracked corners and the camera's measured motion:
// a printed poster (a rectangle with vertical sides on a vertical plane, the camera level)
// fitted to the corners of every view kept while it was tracked. This is the thesis's way of
// fixing the plane's scale with the measured motion (3.30), taken over many views instead of
// one pair of homographies, whose perspective terms are too weak for a poster spanning a few
// degrees (2-8x distance errors, vs_nav_perception/README.md). It measures the size of a
// poster nobody gave, and checks a size somebody did. No ROS.
#pragma once

#include <array>
#include <deque>
#include <string>
#include <vector>

#include "vs_nav_perception/estimation.h"
#include "vs_nav_perception/poster_model.h"

namespace vs_nav_perception {

struct PosterStructureParams {
  double view_spacing = 0.05;         ///< m of camera motion between the views kept
  int max_views = 150;                ///< the oldest views go first
  double min_baseline = 0.3;          ///< m: the kept camera centres must spread this far
  double bearing_sigma_floor = 1e-3;  ///< rad: the smallest corner noise assumed (~0.5 px at f = 554)
  /// relative: the size's sigma is never taken below this. The tracked corners' errors are
  /// not all noise: ESM's poster grows ~0.5 % faster than the true one over a 1.2 m
  /// approach (rendered views, exact motion), which the residuals cannot show and which
  /// puts the size 2-3 % short
  double scale_sigma_floor = 0.03;
  /// rad: below this spread of the directions the poster was seen from, its azimuth is not
  /// fitted but taken as facing the cameras. From one direction only the foreshortening of
  /// its sides tells the azimuth, which a slow drift of the tracked corners decides instead
  /// (a 0.558 m wide poster measured 0.79 m wide from 6 m, head-on, in the simulator)
  double min_view_spread = 0.15;
  /// a view whose corners' RMS residual is more than this many times the median view's is
  /// left out of the fit (twice at most)
  double outlier_gate = 4.0;
};

std::string validate(const PosterStructureParams& p);

struct PosterMeasurement {
  bool valid = false;
  std::string why;                  ///< when not valid
  std::array<Vec3, 4> corners_odom; ///< the triangulated corners
  PosterModel model;                ///< the rectangle in its own frame
  Plane plane_odom;                 ///< that plane (normal horizontal, towards the cameras)
  double scale_sigma = 1.0;         ///< relative 1-sigma of the height (the scale: distances by PnP follow it)
  double baseline = 0.0;            ///< m: largest distance between two kept camera centres
  double rms = 0.0;                 ///< normalized image units (~rad): the corners' residual
  double view_spread = 0.0;         ///< rad: the spread of the directions the poster was seen from
  bool azimuth_fitted = false;      ///< the spread allowed it (else: facing the cameras)
  int outliers = 0;                 ///< views left out of the fit
  int views = 0;
};

/// Views of the tracked poster (its corners, normalized, and the camera's pose in odom),
/// thinned by the camera's motion, and the poster they triangulate to.
class PosterStructure {
 public:
  explicit PosterStructure(const PosterStructureParams& p = {});

  /// A tracked view: corners normalized (x = K⁻¹ m), TL TR BR BL. Returns true when kept
  /// (the camera moved view_spacing since the last kept view, or it is the first).
  bool addView(const std::vector<Vec2>& corners, const Pose3& T_odom_cam);

  /// The rectangle (centre, azimuth, width, height) by Gauss-Newton on the corners' image
  /// residuals over the kept views, started from each corner triangulated on its own; the
  /// size's sigma from the fit's covariance (the residuals' spread, floored).
  PosterMeasurement measure() const;

  void reset() { views_.clear(); }
  int views() const { return static_cast<int>(views_.size()); }

 private:
  struct View {
    std::array<Vec2, 4> x;        ///< the corners, normalized
    std::array<Vec3, 4> bearing;  ///< unit, odom
    Vec3 centre;                  ///< camera centre, odom
    Pose3 T_cam_odom;
  };
  bool triangulate(std::array<Vec3, 4>& X, std::string& why) const;
  bool residuals(const Eigen::Matrix<double, 6, 1>& q, const std::vector<int>& used, Eigen::VectorXd& r) const;
  /// Gauss-Newton from q on the views `used`; r and J at the solution
  bool fit(Eigen::Matrix<double, 6, 1>& q, const std::vector<int>& used, bool azimuth, Eigen::VectorXd& r,
           Eigen::MatrixXd& J) const;
  PosterStructureParams p_;
  std::deque<View> views_;
};

}  // namespace vs_nav_perception
