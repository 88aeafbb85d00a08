// The target's state, owned by the tracker (DESIGN: TRACKING / ESTIMATED / LOST; plus
// BEHIND_CAMERA when the estimated plane is behind the camera): ESM tracking from each
// detection, catching up over the frames that arrived while detection ran; estimation
// from the camera's motion while the poster is out of view; requests for detection at
// start, after a loss, and when the estimated poster is back in view. No ROS.
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "vs_nav_perception/detector.h"
#include "vs_nav_perception/estimation.h"
#include "vs_nav_perception/tracker.h"

namespace vs_nav_perception {

enum class TargetStatus { kTracking = 0, kEstimated = 1, kLost = 2, kBehindCamera = 3 };
const char* toString(TargetStatus s);

enum class EstimationMethod { kHomography, kKnownTarget };

struct TargetParams {
  TrackerParams tracker;
  EstimatorParams estimator;
  EstimationMethod estimation = EstimationMethod::kHomography;
  double target_width = 0.0, target_height = 0.0;  ///< m, for kKnownTarget
  double frame_buffer = 2.0;       ///< s of frames kept to catch up after a detection
  double redetect_margin = 20.0;   ///< px: the estimated poster is "back in view" this far inside the image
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
  bool request_detection = false;     ///< the detector should look at the next frames
  double tracking_ms = 0.0;
};

class TargetManager {
 public:
  /// `reference_region`: the poster's corners in the reference image (the detector's).
  TargetManager(const Quad& reference_region, const TargetParams& params);

  void setIntrinsics(const Intrinsics& K);
  /// The detector's reference image (8-bit grey): see PlanarTracker::setReference.
  void setReference(const cv::Mat& reference);
  bool hasIntrinsics() const { return have_K_; }

  /// A detection computed on the frame stamped `stamp` (s). Found detections are used at
  /// the next onFrame, which catches up from that frame.
  void onDetection(const Detection& d, double stamp);

  /// Processes a frame (8-bit grey) stamped `stamp` (s); `T_odom_cam` is the camera's pose
  /// in odom at that time if odometry is available.
  TargetOutput onFrame(const cv::Mat& gray, double stamp, const std::optional<Pose3>& T_odom_cam);

  const TargetEstimator* estimator() const { return estimator_.get(); }

 private:
  struct Frame {
    double stamp;
    cv::Mat gray;
    std::optional<Pose3> T;
  };
  TargetOutput fromTracking(const TrackResult& r, const std::optional<Pose3>& T, double stamp);
  void fillNormalized(TargetOutput& o) const;

  Quad region_;
  TargetParams params_;
  cv::Mat reference_;
  Intrinsics K_;
  bool have_K_ = false;
  std::unique_ptr<PlanarTracker> tracker_;
  std::unique_ptr<TargetEstimator> estimator_;
  std::deque<Frame> frames_;
  std::optional<std::pair<Detection, double>> pending_;
  bool tracking_ = false;
  double last_seen_ = -1.0;
  std::optional<Pose3> T_last_seen_;
  std::string lost_reason_ = "waiting for the first detection";
};

}  // namespace vs_nav_perception
