#include "vs_nav_perception/target.h"

#include <cmath>
#include <sstream>

namespace vs_nav_perception {

const char* toString(TargetStatus s) {
  switch (s) {
    case TargetStatus::kTracking: return "TRACKING";
    case TargetStatus::kEstimated: return "ESTIMATED";
    case TargetStatus::kLost: return "LOST";
    case TargetStatus::kBehindCamera: return "BEHIND_CAMERA";
  }
  return "?";
}

std::string validate(const TargetParams& p) {
  std::string e = validate(p.tracker) + validate(p.estimator);
  if (p.estimation == EstimationMethod::kKnownTarget && (!(p.target_width > 0) || !(p.target_height > 0)))
    e += "the known-target estimation needs target_width and target_height > 0 m; ";
  if (!(p.frame_buffer > 0)) e += "frame_buffer must be > 0 s; ";
  if (!(p.redetect_margin >= 0)) e += "redetect_margin must be >= 0 px; ";
  return e;
}

TargetManager::TargetManager(const Quad& reference_region, const TargetParams& params)
    : region_(reference_region), params_(params) {
  const std::string err = validate(params_);
  if (!err.empty()) throw std::invalid_argument("bad target parameters: " + err);
  if (!isConvexQuad(region_)) throw std::invalid_argument("the reference region is not a convex quadrilateral");
}

void TargetManager::setIntrinsics(const Intrinsics& K) {
  if (have_K_ && K.fx == K_.fx && K.fy == K_.fy && K.cx == K_.cx && K.cy == K_.cy && K.width == K_.width &&
      K.height == K_.height)
    return;
  K_ = K;
  have_K_ = true;
  tracker_ = std::make_unique<PlanarTracker>(params_.tracker);
  tracker_->setReference(reference_);
  estimator_ = std::make_unique<TargetEstimator>(K_, params_.estimator);
  tracking_ = false;
}

void TargetManager::setReference(const cv::Mat& reference) {
  reference_ = reference;
  if (tracker_) tracker_->setReference(reference_);
}

void TargetManager::onDetection(const Detection& d, double stamp) {
  if (d.found) pending_ = std::make_pair(d, stamp);
}

void TargetManager::fillNormalized(TargetOutput& o) const {
  o.corners_normalized.clear();
  for (const auto& c : o.corners) o.corners_normalized.push_back(K_.normalize(c));
}

TargetOutput TargetManager::fromTracking(const TrackResult& r, const std::optional<Pose3>& T, double stamp) {
  TargetOutput o;
  o.status = TargetStatus::kTracking;
  o.G = r.G;
  o.H_N = K_.Kinv() * r.G * K_.K();
  o.corners = r.corners;
  o.quality = std::clamp(1.0 - r.residual / params_.tracker.max_residual, 0.0, 1.0);
  o.tracking_ms = r.ms;
  last_seen_ = stamp;
  T_last_seen_ = T;
  if (T) {
    if (params_.estimation == EstimationMethod::kKnownTarget) {
      estimator_->setLastTrackedFrame(r.G, *T);
      estimator_->setPlaneFromKnownTarget(r.corners, *T, params_.target_width, params_.target_height);
    } else {
      estimator_->addTrackedFrame(r.G, *T);
    }
  }
  o.time_since_seen = 0.0;
  return o;
}

TargetOutput TargetManager::onFrame(const cv::Mat& gray, double stamp, const std::optional<Pose3>& T) {
  TargetOutput out;
  if (!have_K_) {
    out.reason = "no camera intrinsics yet";
    return out;
  }
  frames_.push_back(Frame{stamp, gray, T});
  while (!frames_.empty() && frames_.front().stamp < stamp - params_.frame_buffer) frames_.pop_front();

  // a detection: start tracking on its frame and catch up to now
  if (pending_) {
    const auto [det, det_stamp] = *pending_;
    pending_.reset();
    auto it = frames_.begin();
    while (it != frames_.end() && std::abs(it->stamp - det_stamp) > 1e-6) ++it;
    std::string why;
    if (it == frames_.end()) {
      lost_reason_ = "the detection's frame is no longer buffered";
    } else if (!tracker_->init(it->gray, region_, det.G, &why)) {
      lost_reason_ = "cannot track the detection: " + why;
    } else {
      tracking_ = true;
      fromTracking(TrackResult{true, "", det.G, det.corners, 0.0, 0, 0.0}, it->T, it->stamp);
      for (++it; tracking_ && it != frames_.end(); ++it) {
        if (it->stamp == stamp) break;  // the current frame is tracked below
        const TrackResult r = tracker_->track(it->gray);
        if (!r.ok) {
          tracking_ = false;
          lost_reason_ = "lost while catching up: " + r.reason;
        } else {
          fromTracking(r, it->T, it->stamp);
        }
      }
    }
  }

  if (tracking_) {
    const TrackResult r = tracker_->track(gray);
    if (r.ok) {
      out = fromTracking(r, T, stamp);
    } else {
      tracking_ = false;
      lost_reason_ = "tracking lost: " + r.reason;
    }
  }

  if (!tracking_) {
    out.reason = lost_reason_;
    out.time_since_seen = last_seen_ >= 0 ? stamp - last_seen_ : -1.0;
    out.request_detection = true;
    if (!estimator_->planeKnown() || !estimator_->hasTrackedFrame()) {
      out.status = TargetStatus::kLost;
      out.reason += last_seen_ >= 0 ? "; the poster's plane is not estimated yet" : "";
    } else if (!T) {
      out.status = TargetStatus::kLost;
      out.reason += "; no odometry to estimate the target";
    } else {
      const auto pred = estimator_->predict(*T, region_);
      out.G = pred.G;
      out.H_N = pred.H_N;
      if (pred.behind) {
        out.status = TargetStatus::kBehindCamera;
        out.reason += "; the estimated poster is behind the camera";
        out.request_detection = false;
      } else {
        out.status = TargetStatus::kEstimated;
        out.corners = pred.corners;
        const double travelled =
            T_last_seen_ ? (T->translation() - T_last_seen_->translation()).norm() : 0.0;
        out.quality = 0.5 / (1.0 + travelled / 2.0);
        // detect only when the estimated poster is back in view
        bool in_view = true;
        const double m = params_.redetect_margin;
        for (const auto& c : pred.corners)
          in_view = in_view && c.x() >= m && c.y() >= m && c.x() <= K_.width - 1 - m && c.y() <= K_.height - 1 - m;
        out.request_detection = in_view;
      }
    }
  }
  if (estimator_->planeKnown() && T) {
    out.plane_known = true;
    out.plane = estimator_->planeInCamera(*T);
  }
  fillNormalized(out);
  return out;
}

}  // namespace vs_nav_perception
