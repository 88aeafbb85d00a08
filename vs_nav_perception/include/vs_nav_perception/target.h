// The target's state, owned by the tracker (DESIGN: TRACKING / ESTIMATED / LOST; plus
// BEHIND_CAMERA when the estimated plane is behind the camera): ESM tracking from each
// detection, catching up over the frames that arrived while detection ran; estimation
// from the camera's motion while the poster is out of view, with its doubt; the poster's
// size (given by the goal and checked, or measured); and the detection it asks for: on
// every frame while the poster is not tracked, at a lower rate while the estimate says it
// is out of view, and a detection that contradicts the estimate wins. No ROS.
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vs_nav_perception/detector.h"
#include "vs_nav_perception/estimation.h"
#include "vs_nav_perception/odometry_history.h"
#include "vs_nav_perception/poster_size.h"
#include "vs_nav_perception/tracker.h"

namespace vs_nav_perception {

enum class TargetStatus { kTracking = 0, kEstimated = 1, kLost = 2, kBehindCamera = 3 };
const char* toString(TargetStatus s);

/// kPosterModel: the plane by PnP on the poster's model (§3.5.5.1), its size the goal's
/// (checked) or measured from the motion (poster_size.h); kHomography: the plane from pairs
/// of tracked homographies and the measured motion (3.30), poorly conditioned for a poster
/// spanning a few degrees (README), kept for comparison.
enum class EstimationMethod { kPosterModel, kHomography };

struct TargetParams {
  TrackerParams tracker;
  EstimatorParams estimator;
  PosterSizeParams size;
  EstimationMethod estimation = EstimationMethod::kPosterModel;
  double frame_buffer = 2.0;       ///< s of frames kept to catch up after a detection
  double redetect_margin = 20.0;   ///< px: the estimated poster is "in view" this far inside the image
  /// s between the detections asked while the estimate says the poster is out of view or
  /// behind the camera (while it says in view, or there is no estimate: every frame)
  double blind_detection_period = 1.0;
  double contradiction_distance = 40.0;  ///< px (mean corner distance): a detection this far from the estimate contradicts it
  double motion_drift = 0.02;   ///< relative: position uncertainty per metre travelled blind, when the odometry has no covariance
  double heading_drift = 0.01;  ///< rad/m: heading uncertainty per metre travelled blind, likewise
  double turn_drift = 0.02;     ///< rad/rad: heading uncertainty per radian turned blind, likewise
};

std::string validate(const TargetParams& p);

struct TargetOutput {
  TargetStatus status = TargetStatus::kLost;
  std::string reason;                 ///< why not tracking
  Mat3 G = Mat3::Identity();          ///< reference -> current, pixels
  Mat3 H_N = Mat3::Identity();        ///< normalized
  Quad corners;                       ///< pixels (empty when LOST / BEHIND_CAMERA)
  std::vector<Vec2> corners_normalized;
  bool plane_known = false;
  Plane plane;                        ///< in the current camera frame, when known
  double quality = 0.0;               ///< 0..1: 1 - residual/max (TRACKING), <= 0.5 decaying with the distance travelled blind (ESTIMATED)
  double time_since_seen = -1.0;      ///< s since the last tracked frame (-1: never seen)
  bool request_detection = false;     ///< the detector should look at the next frame
  double tracking_ms = 0.0;
  /// ESTIMATED / BEHIND_CAMERA: 1-sigma of the estimated poster's centre (m) and of its
  /// bearing from the camera (rad); -1 otherwise
  double position_sigma = -1.0, bearing_sigma = -1.0;
  std::optional<PosterModel> poster;  ///< the poster's model in use (its size)
  SizeSource size_source = SizeSource::kUnknown;
  double scale_sigma = 1.0;           ///< relative 1-sigma of the poster's scale
  double last_detection_stamp = -1.0; ///< stamp of the frame of the newest detection received (found or not)
  std::vector<std::string> events;    ///< what a user must hear (the size measured or contradicted, a contradicted estimate)
};

class TargetManager {
 public:
  /// `reference_region`: the poster's corners in the reference image (the detector's);
  /// `poster_size`: its printed width and height (m) when the goal gives them.
  TargetManager(const Quad& reference_region, const TargetParams& params,
                const std::optional<Vec2>& poster_size = std::nullopt);

  void setIntrinsics(const Intrinsics& K);
  /// The detector's reference image (8-bit grey): see PlanarTracker::setReference.
  void setReference(const cv::Mat& reference);
  bool hasIntrinsics() const { return have_K_; }

  /// A detection computed on the frame stamped `stamp` (s). Found detections are used at
  /// the next onFrame, which catches up from that frame.
  void onDetection(const Detection& d, double stamp);

  /// Processes a frame (8-bit grey) stamped `stamp` (s); `T_odom_cam` is the camera's pose
  /// in odom at that time if odometry is available, `variance` the odometry's uncertainty
  /// then if it reports one.
  TargetOutput onFrame(const cv::Mat& gray, double stamp, const std::optional<Pose3>& T_odom_cam,
                       const std::optional<OdometryVariance>& variance = std::nullopt);

  const TargetEstimator* estimator() const { return estimator_.get(); }
  const PosterSize& posterSize() const { return size_; }

 private:
  struct Frame {
    double stamp;
    cv::Mat gray;
    std::optional<Pose3> T;
    std::optional<OdometryVariance> var;
  };
  TargetOutput fromTracking(const TrackResult& r, const Frame& f, std::vector<std::string>& events);
  /// The poster seen at frame `f` (tracked, or a detection partly out of view): the
  /// estimate and its doubt start again from there.
  void rememberSighting(const Mat3& G, const Quad& corners, const Frame& f);
  /// the estimate at frame `f` against a detection there: a sentence when they disagree
  std::string contradiction(const Detection& d, const Frame& f) const;
  bool inView(const Quad& corners) const;
  void estimate(const Frame& f, TargetOutput& out);
  void fillNormalized(TargetOutput& o) const;

  Quad region_;
  TargetParams params_;
  PosterSize size_;
  cv::Mat reference_;
  Intrinsics K_;
  bool have_K_ = false;
  std::unique_ptr<PlanarTracker> tracker_;
  std::unique_ptr<TargetEstimator> estimator_;
  std::deque<Frame> frames_;
  std::optional<std::pair<Detection, double>> pending_;
  double last_detection_stamp_ = -1.0;
  double last_blind_request_ = -1e9;
  bool tracking_ = false;
  double last_seen_ = -1.0;
  std::optional<Pose3> T_last_seen_;
  std::optional<OdometryVariance> var_last_seen_;
  std::optional<Vec3> centre_last_seen_;  ///< the poster's centre in odom at the last tracked frame
  std::optional<Pose3> T_previous_;       ///< the previous frame's camera pose (the path travelled blind)
  double travelled_blind_ = 0.0;          ///< m of camera path since the last tracked frame
  double turned_blind_ = 0.0;             ///< rad turned since the last tracked frame
  std::string lost_reason_ = "waiting for the first detection";
};

}  // namespace vs_nav_perception
