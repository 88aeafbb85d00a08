// Stereo visual odometry (thesis Appendix B.6; libviso2's scheme is the well-known anchor,
// this is our own): features spread over a key pair's left image by bucketing, matched
// into its right image along the rows and triangulated in its left camera (B.36); each new
// pair is matched round the circle left_key -> right_key -> right_cur -> left_cur ->
// left_key (Fig. B.2: a match survives only when the circle closes), and its motion from
// the key pair fitted by RANSAC over minimal sets of 3 matches and Gauss–Newton (Appendix
// B.4) on the sum of left and right reprojection errors (B.37)-(B.39). Matching against a
// key pair (renewed when the overlap or the inliers shrink) instead of the previous pair
// keeps per-pair tracking errors from adding up while the robot moves slowly. A renewed key
// pair's pose is refined against the points of the last key pairs (a local bundle adjustment
// with their poses held, Ceres; `refineInWindow`). The chain for base_link is
// stereo_trajectory.h's; the whole, as the nodelet runs it, stereo_pipeline.h's. No ROS.
#pragma once

#include <optional>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vs_nav_perception/motion_fit.h"
#include "vs_nav_perception/stereo_camera.h"
#include "vs_nav_perception/stereo_odometry_params.h"

namespace vs_nav_perception {

/// What one pair gave.
struct StereoFrame {
  bool first = false;      ///< the first pair (or the first after a reset): the origin, no motion
  bool trusted = false;    ///< the motion is a good fit
  std::string reason;      ///< why not trusted, or why the pair was refused
  bool refused = false;    ///< bad input: nothing changed (the next pair is matched as if this one never came)
  bool new_key = false;    ///< this pair became the key pair (after its motion was fitted)
  int features = 0;        ///< points of the key pair (detected, matched in its right image)
  int circle_matches = 0;  ///< ... whose circle closed in this pair
  int inliers = 0;
  double rms = 0.0;        ///< px
  double dt = 0.0;         ///< s since the previous pair
  double ms = 0.0;         ///< wall time spent on this pair
  MotionFit motion;        ///< from the key pair (motion.ok when the fit converged)
  /// trusted: the left camera in the key pair's camera as it was when the key pair was made
  /// (the fit's pose then); the key pair's windowed refinement, made at the pair after, enters
  /// as a correction from that pair on
  Pose3 T_key_cur = Pose3::Identity();
  Pose3 T_prev_cur = Pose3::Identity();  ///< trusted: the motion since the previous pair
  /// the key pair made at the previous pair was refined against the window at this one (the
  /// work deferred by a pair: the renewal's own pair then costs the fit and the new key pair
  /// alone; in T_key_cur from this pair on)
  bool refined = false;
  int window_points = 0;   ///< points of the window seen by it (refined)
  int window_keys = 0;     ///< key pairs of the window it was refined against
};

/// The stateful front end: one rectified pair after the other (mono8, the camera's size).
class StereoOdometry {
 public:
  /// Throws std::invalid_argument naming every bad parameter. `T_base_cam`: the left camera
  /// (optical) in base_link, for the planar prior (without it the prior is off).
  StereoOdometry(const StereoCamera& camera, const StereoOdometryParams& params,
                 const std::optional<Pose3>& T_base_cam = std::nullopt);

  /// Bad input (sizes, types, a stamp not after the last one) is refused with the reason
  /// and changes nothing. A pair identical to the previous one (a frozen camera) is not
  /// trusted. A pair that cannot be matched to the key pair becomes the key pair.
  StereoFrame process(const cv::Mat& left, const cv::Mat& right, double stamp);
  void reset();

  const StereoCamera& camera() const { return camera_; }
  const StereoOdometryParams& params() const { return p_; }

 private:
  struct Pair {
    cv::Mat left, right;
    /// one pyramid per image, max(klt_levels, stereo_levels) deep: the temporal legs use its
    /// first klt_levels (the same levels a shallower pyramid would have)
    std::vector<cv::Mat> pyr_left, pyr_right;
    double stamp = 0.0;
  };
  /// where a later key pair of the window saw a key pair's point
  struct Sighting {
    long key_id = 0;
    Vec2 left, right;
  };
  struct KeyPair {
    long id = 0;
    Pair pair;
    std::vector<cv::Point2f> left, right;  ///< the matched features
    std::vector<Vec3> points;              ///< ... triangulated (B.36), its left camera
    std::vector<std::vector<Sighting>> sightings;  ///< per point, by later key pairs of the window
    Pose3 T_window_cam = Pose3::Identity();  ///< its left camera in the window frame
  };

  /// Makes `pair` the key pair (features, their right matches, their points) at
  /// `T_window_cam`; `keep_window`: the older key pairs stay (a trusted renewal).
  void makeKey(const Pair& pair, const Pose3& T_window_cam, bool keep_window);
  /// The key pair's points round the circle (Fig. B.2) into `cur`, started where
  /// `T_key_pred` puts them; ids: the key point of each match.
  void circleMatch(const KeyPair& key, const Pair& cur, const Pose3& T_key_pred, std::vector<CircleMatch>& matches,
                   std::vector<int>& ids) const;
  /// What the fit that renewed the key pair left for its refinement, at the next pair.
  struct PendingRefinement {
    std::vector<CircleMatch> matches;  ///< the previous key pair's circles into the new one
    std::vector<int> ids;
    std::vector<int> inliers;          ///< of the fit
    double rms = 0.0;                  ///< px, of the fit
  };
  /// The key pair (the last of keys_, its pose the fit's) refined against the older key pairs
  /// of the window; on success its pose is the refinement's, key_correction_ the change, and
  /// the sightings are recorded. The window is trimmed to window_keys after it.
  void refineNewKey(const PendingRefinement& pending, StereoFrame& f);

  StereoCamera camera_;
  StereoOdometryParams p_;
  std::optional<PlanarPrior> prior_;
  std::vector<KeyPair> keys_;                      ///< the window, the key pair last
  long next_key_id_ = 0;
  Pair prev_;
  std::optional<PendingRefinement> pending_;       ///< the key pair's refinement, due at the next pair
  Pose3 key_correction_ = Pose3::Identity();       ///< the key pair's refined pose in its pose when made
  Pose3 T_key_prev_pub_ = Pose3::Identity();       ///< the previous pair's T_key_cur (as published)
  Pose3 T_key_prev_ = Pose3::Identity();           ///< the previous pair in the key pair's camera (the fit's)
  Pose3 last_motion_ = Pose3::Identity();          ///< the previous pair's motion (the prediction)
  int key_inliers_ = 0;                            ///< inliers of the first fit against the key pair
  float disparity_guess_ = 20.0f;  ///< px: the key pair's median disparity (the stereo legs' start)
  std::mt19937 rng_;
};

}  // namespace vs_nav_perception
