// The windowed refinement of a new key pair (ours): a local bundle adjustment over the
// window's points with the older key poses held (Ceres).
#pragma once

#include <string>
#include <vector>

#include "vs_nav_perception/motion_fit.h"

namespace vs_nav_perception {

/// One sighting of a point in the window: `key` indexes the window's key poses, −1 is the
/// new key pair; pixels in its left and right images.
struct WindowObservation {
  int key = -1;
  Vec2 left = Vec2::Zero(), right = Vec2::Zero();
};

/// A point of the window: X (window frame, the initial guess) and where it was seen.
struct WindowPoint {
  Vec3 X = Vec3::Zero();
  std::vector<WindowObservation> seen;
};

struct WindowRefinement {
  bool ok = false;
  Pose3 T_window_new = Pose3::Identity();  ///< the new key pair's left camera in the window frame
  int points = 0, observations = 0;        ///< used (points seen by the new key pair)
  double rms_before = 0.0, rms_after = 0.0;  ///< px over the observations' coordinates
  std::vector<bool> inlier;                ///< per point: its sighting by the new pair within the gate after the fit
  std::string reason;                      ///< why not ok
};

/// The windowed refinement of a new key pair (ours; a local bundle adjustment with the older
/// key poses held): the new pose and the points seen by it, by Levenberg–Marquardt (Ceres) on
/// the left and right reprojection errors of all their sightings (B.39) with a Huber loss of
/// `huber` px, and the planar prior on the motion from key `prior_key` (its residuals times
/// `pixel_sigma`). Key poses are left cameras in the window frame. Points not seen by the new
/// pair are left out (they do not move it).
WindowRefinement refineInWindow(const StereoCamera& c, const std::vector<Pose3>& T_window_keys,
                                const std::vector<WindowPoint>& points, const Pose3& T_window_new, double huber,
                                double gate, int iterations, const PlanarPrior* prior = nullptr, int prior_key = -1,
                                double pixel_sigma = 1.0);

}  // namespace vs_nav_perception
