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
// with their poses held, Ceres; `refineInWindow`). Then the
// chain for base_link with the fits' covariances, and a bounded hold of the last velocity
// over pairs the fit cannot be trusted on. No ROS.
#pragma once

#include <deque>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace vs_nav_perception {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Pose3 = Eigen::Isometry3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

/// A rectified stereo pair: both views share K; the right camera sits `baseline` m along
/// the left camera's x axis (right P[0][3] = -fx * baseline).
struct StereoCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< px
  double baseline = 0;                     ///< m
  int width = 0, height = 0;               ///< px
};

/// "" when usable, else every reason it is not (focal lengths, principal point, size, baseline).
std::string validate(const StereoCamera& c);

/// The pair from the rectified projection matrices (3×4, row-major, ROS camera_info P) of
/// the left and right views: fx, fy, cx, cy of the left, baseline = −P_right[3] / fx. ""
/// or why the two do not make a rectified pair (then also `validate`'s reasons).
std::string stereoCameraFromProjections(const double* P_left, const double* P_right, int width, int height,
                                        StereoCamera& out);

/// (B.36): the point seen at `left` and `right` (px, same row) in the left camera frame
/// (x right, y down, z forward), m. The disparity left.x - right.x must be > 0.
Vec3 triangulate(const StereoCamera& c, const Vec2& left, const Vec2& right);

/// (B.37)-(B.38): where a point of the current left camera frame projects in the current
/// left (d = 0) and right (d = b) images.
Vec2 projectLeft(const StereoCamera& c, const Vec3& X);
Vec2 projectRight(const StereoCamera& c, const Vec3& X);
/// Y (current left camera frame) in front of the camera and projecting within `threshold` px
/// of `left` and of `right`, each.
bool reprojectsWithin(const StereoCamera& c, const Vec3& Y, const Vec2& left, const Vec2& right, double threshold);

struct StereoOdometryParams {
  // features (bucketing spreads them over the image)
  int bucket_cols = 10, bucket_rows = 8;  ///< grid of buckets
  int features_per_bucket = 8;            ///< at most, strongest first
  double feature_quality = 0.002;         ///< Shi–Tomasi response, relative to the strongest
  double feature_min_distance = 8.0;      ///< px between features
  int border = 10;                        ///< px kept free at the image edges
  // tracking (pyramidal Lucas–Kanade on each leg of the circle)
  int klt_window = 11;                    ///< px, odd (larger windows bias the floor's perspective-distorted patches)
  int klt_levels = 3;                     ///< pyramid levels of the temporal legs
  int stereo_levels = 4;                  ///< ... and of the stereo legs (large disparities)
  double max_row_error = 1.0;             ///< px: |v_left - v_right| of a stereo match (rectified)
  double min_disparity = 0.5;             ///< px (beyond ~fx b / 0.5 m points carry no depth)
  double max_disparity = 128.0;           ///< px
  double circle_tolerance = 0.5;          ///< px: the circle must close this well (Fig. B.2)
  // motion (B.39)
  int ransac_iterations = 100;
  double inlier_threshold = 1.0;          ///< px: reprojection error in both images, each
  int gauss_newton_iterations = 10;
  int min_inliers = 20;                   ///< fewer: the frame is not trusted
  double min_inlier_ratio = 0.3;          ///< of the circle matches; fewer: not trusted
  double max_speed = 2.0;                 ///< m/s: faster is implausible (not trusted)
  double max_turn_rate = 3.0;             ///< rad/s
  double max_dt = 1.0;                    ///< s between pairs; longer: not trusted (tracking across a gap)
  // the key pair is renewed when, for the current pair, ...
  double key_min_inlier_ratio = 0.8;      ///< ... the inliers fall below this share of the first fit's against the key pair
  double key_max_distance = 0.4;          ///< m ... or it is this far from the key pair
  double key_max_angle = 0.25;            ///< rad ... or turned this much
  // the planar, non-holonomic prior on base_link's motion since the key pair (needs the
  // camera's mounting; any sigma 0 = that term off, all 0 = the 6-DoF fit of (B.39) alone)
  double planar_height_sigma = 0.005;     ///< m: base_link's vertical motion (a flat floor)
  double planar_tilt_sigma = 0.005;       ///< rad: its roll and pitch
  double planar_lateral_sigma = 0.002;    ///< m: its sideways offset from the arc (a differential drive)
  // the windowed refinement of each new key pair (ours): its pose fitted against the points
  // of the last window_keys key pairs (their poses held), the points refined with it
  int window_keys = 2;                    ///< key pairs (the previous one included) a new key pair is refined against; 1 = off
  double window_gate = 2.0;               ///< px: an older key pair's circle match is used when within this of the prediction (each image)
  int window_iterations = 10;             ///< Levenberg–Marquardt iterations of the refinement
  unsigned seed = 1;                      ///< RANSAC's generator
};

/// "" or every bad parameter, named.
std::string validate(const StereoOdometryParams& p);

/// One matched circle: the feature in the four images (px), "prev" being the pair the
/// points are triangulated in (the key pair).
struct CircleMatch {
  Vec2 left_prev, right_prev, right_cur, left_cur;
};

/// The motion of the left camera between two pairs, fitted on circle matches.
struct MotionFit {
  bool ok = false;
  Pose3 T_prev_cur = Pose3::Identity();  ///< the current left camera in the earlier one
  /// of (δt, δω) (m, rad): t' = t + δt, R' = exp(δω) R of T_prev_cur, axes of the earlier
  /// camera; σ² (JᵀJ)⁻¹ with σ² the residual variance over the inliers
  Mat6 covariance = Mat6::Identity();
  std::vector<int> inliers;              ///< indices into the matches
  double rms = 0.0;                      ///< px over the inliers' 4 coordinates
};

/// What a wheeled robot's camera cannot do between two pairs: base_link (the camera's
/// mounting `T_base_cam`) moves on the floor, without height change or tilt, and along the
/// arc of its heading change (no sideways slip). Facing a single wall with few features the
/// 6-DoF fit trades a yaw for a sideways shift (both move the image alike); the prior
/// settles that trade. Residuals, each over its sigma, for base_link's motion M = T_bc C T_bc⁻¹
/// (C the camera's), θ its yaw:
///   r_h = M_t,z,  r_roll = M_R(1,2),  r_pitch = M_R(0,2),  r_lat = −sin(θ/2) M_t,x + cos(θ/2) M_t,y
struct PlanarPrior {
  Pose3 T_base_cam = Pose3::Identity();
  double height_sigma = 0.0;   ///< m, 0 = off
  double tilt_sigma = 0.0;     ///< rad, 0 = off
  double lateral_sigma = 0.0;  ///< m, 0 = off
  bool active() const { return height_sigma > 0 || tilt_sigma > 0 || lateral_sigma > 0; }
  /// the residuals (each over its sigma; 0 for a term that is off) of the camera motion C
  Eigen::Vector4d residuals(const Pose3& C) const;
};

/// The prior of the parameters' planar_* terms for the camera mounted at `T_base_cam`.
PlanarPrior planarPriorOf(const StereoOdometryParams& p, const Pose3& T_base_cam);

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

/// RANSAC on minimal sets of 3 matches, each fitted by Gauss–Newton from no motion; then
/// Gauss–Newton on all inliers of the best set (twice, re-selecting the inliers; the second
/// time with `prior` when given, weighed against the first fit's pixel residuals).
MotionFit estimateMotion(const StereoCamera& c, const std::vector<CircleMatch>& matches, const StereoOdometryParams& p,
                         std::mt19937& rng, const PlanarPrior* prior = nullptr);

/// Gauss–Newton on (B.39) from `T_prev_cur`: the points X (previous left camera frame) seen
/// at `left` / `right` (px) in the current pair; with `prior`, its residuals times
/// `pixel_sigma` (px) join the sum. Returns false when the normal equations are singular or a
/// point goes behind the camera. `sse`: the image residuals' alone.
bool refineMotion(const StereoCamera& c, const std::vector<Vec3>& X, const std::vector<Vec2>& left,
                  const std::vector<Vec2>& right, int iterations, Pose3& T_prev_cur, Mat6* JtJ = nullptr,
                  double* sse = nullptr, const PlanarPrior* prior = nullptr, double pixel_sigma = 1.0);

/// The stereo legs' matcher on its own: each left point (px) tracked into the right image
/// along its row (pyramidal Lucas–Kanade from `disparity_guess` px), kept when the row and
/// disparity constraints hold. Returns the indices kept; `right` gets every point's match.
std::vector<int> matchStereo(const cv::Mat& left, const cv::Mat& right, const std::vector<cv::Point2f>& points,
                             const StereoOdometryParams& p, float disparity_guess, std::vector<cv::Point2f>& right_points);

/// Shi–Tomasi corners of `image`, strongest first, at most features_per_bucket in each of
/// the bucket_cols × bucket_rows buckets, none within `border` px of the edges.
std::vector<cv::Point2f> detectBucketed(const cv::Mat& image, const StereoOdometryParams& p);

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

/// Recent stamped poses (the wheel odometry, for bridging): the pose at any stamp between
/// two of them, interpolated, or just after the newest.
/// A pose with the time it is for: a PoseHistory's, a heading source's fix.
struct StampedPose3 {
  double stamp = 0.0;  ///< s
  Pose3 pose = Pose3::Identity();
};

class PoseHistory {
 public:
  explicit PoseHistory(double max_gap = 0.2, double max_extrapolation = 0.1, std::size_t capacity = 200)
      : max_gap_(max_gap), max_extrapolation_(max_extrapolation), capacity_(capacity) {}
  /// Stamps must not go backwards (older ones are dropped).
  void add(double stamp, const Pose3& pose);
  /// Interpolated between the poses around `t` (at most max_gap s apart), or the newest
  /// before `t` when it is at most max_extrapolation s older; else nothing.
  std::optional<Pose3> at(double t) const;
  /// The same with the stamp the pose is for: `t` when interpolated, the newest pose's
  /// stamp when that is held.
  std::optional<StampedPose3> stampedAt(double t) const;

 private:
  double max_gap_, max_extrapolation_;
  std::size_t capacity_;
  std::vector<std::pair<double, Pose3>> poses_;
};

/// The wheel odometry's systematic errors, learnt from the trusted VO, for bridging the pairs
/// the VO cannot be trusted on. A differential drive's usual model (as UMBmark's): a distance
/// scale (wheel radii), a turn scale (the wheel base) and a heading drift per metre (unequal
/// wheels):  ds = distance_scale · ds_wheel,  dθ = turn_scale · dθ_wheel + heading_drift · |ds_wheel|,
/// by least squares over the increments both saw (base_link's planar motion between pairs),
/// older ones forgotten with the time constant `memory`. A term is applied only once the
/// motion seen excites it (`min_turn` rad turned, `min_distance` m driven), within
/// ±`max_correction`; until then the wheel odometry is taken as it is.
class WheelCalibration;

/// WheelCalibration's parameters (outside the class: a default argument of its constructor).
struct WheelCalibrationParams {
  double memory = 120.0;        ///< s: time constant of forgetting
  double min_turn = 1.0;        ///< rad turned (forgetting-weighted) before turn_scale is used
  double min_distance = 2.0;    ///< m driven before distance_scale and heading_drift are used
  double max_correction = 0.1;  ///< |scale − 1| and |heading_drift| (rad/m) at most
};

class WheelCalibration {
 public:
  using Params = WheelCalibrationParams;
  /// Throws std::invalid_argument with `validate`'s reasons.
  explicit WheelCalibration(const Params& p = Params{});
  /// One increment of base_link seen by both, `dt` s after the previous one.
  void add(const Pose3& wheel, const Pose3& vo, double dt);
  /// The wheel increment corrected, as the planar arc it describes.
  Pose3 correct(const Pose3& wheel) const;
  double distanceScale() const;  ///< 1 until min_distance
  double turnScale() const;      ///< 1 until min_turn
  double headingDrift() const;   ///< rad/m, 0 until min_distance
  std::string describe() const;  ///< the three, for a log line

 private:
  /// (turn_scale, heading_drift) of the excited terms, the others at (1, 0)
  Eigen::Vector2d turnModel() const;
  Params p_;
  double dd_ = 0, dv_ = 0;                          ///< Σ ds_w², Σ ds_w ds_v
  Eigen::Matrix2d A_ = Eigen::Matrix2d::Zero();     ///< Σ x xᵀ with x = (dθ_w, |ds_w|)
  Eigen::Vector2d b_ = Eigen::Vector2d::Zero();     ///< Σ x dθ_v
  double turned_ = 0, driven_ = 0;                  ///< Σ |dθ_w|, Σ |ds_w| (forgetting-weighted)
};

/// "" or every bad parameter, named.
std::string validate(const WheelCalibrationParams& p);

/// base_link's motion along an arc on the floor: `distance` m along it (signed), heading
/// change `yaw` rad, the chord at half the heading change.
Pose3 arcMotion(double distance, double yaw);

/// The chain of camera motions as base_link poses in the VO's own odometry frame (the
/// first pair's base_link), with velocities and covariances.
class StereoTrajectory {
 public:
  struct Params {
    double hold_time = 0.5;        ///< s an untrusted stretch keeps the last velocity; then standstill
    double velocity_noise = 0.1;   ///< m/s (and rad/s) of velocity uncertainty per √s while not trusted
    double bridge_noise = 0.05;    ///< 1σ error of a wheel-odometry increment bridging an untrusted pair, fraction of it
    bool calibrate_wheel = true;   ///< learn the wheel odometry's systematic errors from the trusted VO, correct bridges by them
    WheelCalibration::Params calibration;
    /// rad: a heading source's turn between two pairs that differs from the VO's (or the
    /// bridge's) by more is not believed: the heading goes on by the VO's turn and the
    /// source is re-anchored (a reset, a jump, a source that fell back to a bad heading); 5
    /// times this while the VO only holds its last velocity or assumes standstill
    double heading_max_gap = 0.02;
    /// (0, 1]: per pair, the heading moves this share of the way to the heading source's (a
    /// complementary filter: the VO's turns over a few pairs, the source's beyond; 1 = the
    /// source's as it is; so it is taken while the VO holds or assumes standstill)
    double heading_gain = 0.2;
    /// the robot drives on a flat floor: each of the VO's steps is taken as the floor motion
    /// it describes (its translation along the floor, its turn about the vertical), so the
    /// pose keeps z, roll and pitch at 0 and their errors do not enter the heading (as
    /// robot_localization's two_d_mode)
    bool two_d_mode = true;
  };
  struct State {
    double stamp = 0.0;
    Pose3 T_odom_base = Pose3::Identity();
    Mat6 pose_covariance = Mat6::Zero();  ///< (x y z, rotations about x y z), odom axes about the robot
    Vec6 twist = Vec6::Zero();            ///< base_link: vx vy vz wx wy wz
    Mat6 twist_covariance = Mat6::Identity();
    bool trusted = false;                 ///< this update came from a trusted fit
    bool holding = false;                 ///< ... or from the held velocity
    bool bridged = false;                 ///< ... or from the wheel odometry's increment
    bool heading_aided = false;           ///< the heading is the heading source's (else the VO's own turns since the last aided pair)
    std::string reason;
  };

  /// `T_base_cam`: the left camera (optical) in base_link.
  StereoTrajectory(const Pose3& T_base_cam, const Params& params);
  /// Adds one processed pair (refused pairs change nothing and return the last state).
  /// `wheel_pose`: base_link at `stamp` by the wheel odometry (in its own odom frame), when
  /// known: an untrusted pair is bridged with the wheel odometry's motion since the previous
  /// pair's (both known), else the last velocity is held for hold_time, then standstill is
  /// assumed.
  /// `heading`: base_link by a heading source whose heading drifts less than the VO's (the
  /// laser odometry's scan matching: vs_nav_obstacles' LaserOdometry), at `stamp` or shortly
  /// before, when known. The pose then takes the source's heading (its turns since it was
  /// anchored to the VO's frame), plus the VO's turn since the fix's stamp, and the VO's
  /// translation steps re-chained along it; roll and pitch stay the VO's. Without a fix (or
  /// where the source's turn since the last one disagrees with the VO's by more than
  /// heading_max_gap) the VO's own turns carry the heading, and the source is anchored again
  /// when it is back: the pose never jumps.
  const State& add(const StereoFrame& f, double stamp, const std::optional<Pose3>& wheel_pose = std::nullopt,
                   const std::optional<StampedPose3>& heading = std::nullopt);
  const State& state() const { return s_; }
  bool started() const { return started_; }
  const WheelCalibration& calibration() const { return calibration_; }

 private:
  Pose3 T_base_cam_;
  Params p_;
  State s_;
  Pose3 key_pose_ = Pose3::Identity();  ///< base_link at the key pair, odom
  Mat6 key_covariance_ = Mat6::Zero();
  bool started_ = false;
  double last_trusted_ = -1e9;
  std::optional<Pose3> last_wheel_;     ///< the wheel odometry's pose at the previous pair
  WheelCalibration calibration_;
  /// s_ from the VO's chain (vo_): its steps (on the floor in 2-D mode) after the last pose,
  /// with the heading source's heading when there is one
  void output(const Pose3& vo_before, const std::optional<StampedPose3>& heading, bool first);
  /// The VO's heading (unwrapped) at `t`, interpolated over the last pairs
  double voYawAt(double t) const;
  State vo_;                            ///< the VO's own chain (s_ in 3-D and without the heading source)
  std::deque<std::pair<double, double>> vo_yaws_;  ///< (stamp, the VO's unwrapped heading) of the last pairs
  double heading_offset_ = 0.0;         ///< rad: the source's heading + this = the pose's heading at the fix
  std::optional<std::pair<double, double>> last_fix_;  ///< (the VO's heading, the source's) at the last fix, while anchored
};

}  // namespace vs_nav_perception
