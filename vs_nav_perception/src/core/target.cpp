#include "vs_nav_perception/target.h"

#include <cmath>
#include <sstream>

namespace vs_nav_perception {
namespace {

/// The homography method's scale has no measured sigma: its distances were 2-8x off where
/// it was measured (README), so its estimate is given no more credit than this.
constexpr double kHomographyScaleSigma = 1.0;

Vec2 centroid(const Quad& q) {
  Vec2 c = Vec2::Zero();
  for (const auto& p : q) c += p / double(q.size());
  return c;
}

std::string px(const Vec2& p) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(0);
  os << "(" << p.x() << ", " << p.y() << ")";
  return os.str();
}

}  // namespace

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
  std::string e = validate(p.tracker) + validate(p.estimator) + validate(p.size);
  if (!(p.frame_buffer > 0)) e += "frame_buffer must be > 0 s; ";
  if (!(p.redetect_margin >= 0)) e += "redetect_margin must be >= 0 px; ";
  if (!(p.blind_detection_period >= 0) || !std::isfinite(p.blind_detection_period))
    e += "blind_detection_period must be >= 0 s; ";
  if (!(p.contradiction_distance > 0)) e += "contradiction_distance must be > 0 px; ";
  if (!(p.motion_drift >= 0) || !(p.heading_drift >= 0) || !(p.turn_drift >= 0))
    e += "motion_drift, heading_drift and turn_drift must be >= 0; ";
  return e;
}

TargetManager::TargetManager(const Quad& reference_region, const TargetParams& params,
                             const std::optional<Vec2>& poster_size)
    : region_(reference_region), params_(params), size_(poster_size, params.size) {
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
  last_detection_stamp_ = std::max(last_detection_stamp_, stamp);
  if (d.found) pending_ = std::make_pair(d, stamp);
}

void TargetManager::fillNormalized(TargetOutput& o) const {
  o.corners_normalized.clear();
  for (const auto& c : o.corners) o.corners_normalized.push_back(K_.normalize(c));
}

bool TargetManager::inView(const Quad& corners) const {
  const double m = params_.redetect_margin;
  for (const auto& c : corners)
    if (!(c.x() >= m && c.y() >= m && c.x() <= K_.width - 1 - m && c.y() <= K_.height - 1 - m)) return false;
  return true;
}

TargetOutput TargetManager::fromTracking(const TrackResult& r, const Frame& f, std::vector<std::string>& events) {
  TargetOutput o;
  o.status = TargetStatus::kTracking;
  o.G = r.G;
  o.H_N = K_.Kinv() * r.G * K_.K();
  o.corners = r.corners;
  o.quality = std::clamp(1.0 - r.residual / params_.tracker.max_residual, 0.0, 1.0);
  o.tracking_ms = r.ms;
  last_seen_ = f.stamp;
  if (f.T) {
    if (params_.estimation == EstimationMethod::kPosterModel) {
      bool inside = true;
      const double m = params_.size.view_margin;
      for (const auto& c : r.corners) inside = inside && c.x() >= m && c.y() >= m && c.x() <= K_.width - 1 - m && c.y() <= K_.height - 1 - m;
      std::vector<Vec2> x;
      for (const auto& c : r.corners) x.push_back(K_.normalize(c));
      const std::string e = inside ? size_.addView(x, *f.T) : "";
      if (!e.empty()) events.push_back(e);
      if (size_.model()) estimator_->setPlaneFromModel(r.corners, *f.T, *size_.model());
    } else {
      estimator_->addTrackedFrame(r.G, *f.T);
    }
  }
  rememberSighting(r.G, r.corners, f);
  o.time_since_seen = 0.0;
  return o;
}

void TargetManager::rememberSighting(const Mat3& G, const Quad& corners, const Frame& f) {
  T_last_seen_ = f.T;
  var_last_seen_ = f.var;
  travelled_blind_ = turned_blind_ = 0.0;
  if (!f.T) return;
  estimator_->setLastTrackedFrame(G, *f.T);
  // the poster's centre where the plane puts it: what the estimate's doubt is about
  if (estimator_->planeKnown()) {
    const Plane pl = estimator_->planeInCamera(*f.T);
    const Vec2 c = K_.normalize(centroid(corners));
    const Vec3 ray(c.x(), c.y(), 1.0);
    const double den = pl.n.dot(ray);
    if (den > 1e-6) centre_last_seen_ = *f.T * (pl.d / den * ray);
  }
}

std::string TargetManager::contradiction(const Detection& d, const Frame& f) const {
  if (tracking_ || last_seen_ < 0 || !f.T || !estimator_->planeKnown() || !estimator_->hasTrackedFrame()) return "";
  const auto pred = estimator_->predict(*f.T, region_);
  const double width = (d.corners[1] - d.corners[0]).norm();
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(0);
  const std::string detected = "detected at " + px(centroid(d.corners)) + ", " + std::to_string(int(width)) + " px wide";
  if (pred.behind) {
    os << "a detection contradicts the estimate: estimated behind the camera, " << detected;
  } else {
    double dist = 0;
    for (int c = 0; c < 4; ++c) dist += (pred.corners[c] - d.corners[c]).norm() / 4.0;
    // near the image's edge the estimate may say "out of view" and be right all the same:
    // only the distance counts
    if (dist <= params_.contradiction_distance) return "";
    os << "a detection contradicts the estimate: estimated at " << px(centroid(pred.corners))
       << (inView(pred.corners) ? "" : " (out of view)") << ", " << detected << ", " << dist << " px apart";
  }
  os << "; the detection wins";
  return os.str();
}

void TargetManager::estimate(const Frame& f, TargetOutput& out) {
  if (!estimator_->planeKnown() || !estimator_->hasTrackedFrame()) {
    out.status = TargetStatus::kLost;
    if (last_seen_ >= 0)
      out.reason += params_.estimation == EstimationMethod::kPosterModel
                        ? "; the poster's size is not known yet (" + size_.lastMeasurement().why + ")"
                        : "; the poster's plane is not estimated yet";
    return;
  }
  if (!f.T) {
    out.status = TargetStatus::kLost;
    out.reason += "; no odometry to estimate the target";
    return;
  }
  const auto pred = estimator_->predict(*f.T, region_);
  out.G = pred.G;
  out.H_N = pred.H_N;
  // the doubt: the scale's sigma and the motion's since the last tracked frame (the
  // odometry's covariance growth when it reports one, else the drift model on the path)
  if (centre_last_seen_ && T_last_seen_) {
    const bool with_cov = f.var && var_last_seen_ && f.var->xy - var_last_seen_->xy > 0;
    const double var_xy =
        with_cov ? f.var->xy - var_last_seen_->xy : std::pow(params_.motion_drift * travelled_blind_, 2);
    const double var_yaw = f.var && var_last_seen_ && f.var->yaw - var_last_seen_->yaw > 0
                               ? f.var->yaw - var_last_seen_->yaw
                               : std::pow(params_.heading_drift * travelled_blind_, 2) +
                                     std::pow(params_.turn_drift * turned_blind_, 2);
    const double scale_sigma =
        params_.estimation == EstimationMethod::kPosterModel ? size_.scaleSigma() : kHomographyScaleSigma;
    const EstimateDoubt doubt = estimateDoubt(*centre_last_seen_, *T_last_seen_, *f.T, scale_sigma, var_xy, var_yaw);
    out.position_sigma = doubt.position_sigma;
    out.bearing_sigma = doubt.bearing_sigma;
  }
  if (pred.behind) {
    out.status = TargetStatus::kBehindCamera;
    out.reason += "; the estimated poster is behind the camera";
    return;
  }
  out.status = TargetStatus::kEstimated;
  out.corners = pred.corners;
  const double travelled = T_last_seen_ ? (f.T->translation() - T_last_seen_->translation()).norm() : 0.0;
  out.quality = 0.5 / (1.0 + travelled / 2.0);
}

TargetOutput TargetManager::onFrame(const cv::Mat& gray, double stamp, const std::optional<Pose3>& T,
                                    const std::optional<OdometryVariance>& variance) {
  TargetOutput out;
  if (!have_K_) {
    out.reason = "no camera intrinsics yet";
    return out;
  }
  frames_.push_back(Frame{stamp, gray, T, variance});
  while (!frames_.empty() && frames_.front().stamp < stamp - params_.frame_buffer) frames_.pop_front();
  std::vector<std::string> events;

  // a detection: start tracking on its frame and catch up to now; one that disagrees with
  // the estimate wins (and is said)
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
      // not trackable (partly out of view), but it says where the poster is: the estimate
      // starts again from it
      if (it->T && estimator_->planeKnown()) {
        const std::string c = contradiction(det, *it);
        if (!c.empty()) events.push_back(c);
        rememberSighting(det.G, det.corners, *it);
      }
    } else {
      const std::string c = contradiction(det, *it);
      if (!c.empty()) events.push_back(c);
      tracking_ = true;
      fromTracking(TrackResult{true, "", det.G, det.corners, 0.0, 0, 0.0}, *it, events);
      for (++it; tracking_ && it != frames_.end(); ++it) {
        if (it->stamp == stamp) break;  // the current frame is tracked below
        const TrackResult r = tracker_->track(it->gray);
        if (!r.ok) {
          tracking_ = false;
          lost_reason_ = "lost while catching up: " + r.reason;
        } else {
          fromTracking(r, *it, events);
        }
      }
    }
  }

  if (tracking_) {
    const TrackResult r = tracker_->track(gray);
    if (r.ok) {
      out = fromTracking(r, frames_.back(), events);
    } else {
      tracking_ = false;
      lost_reason_ = "tracking lost: " + r.reason;
    }
  }

  if (!tracking_) {
    if (T && T_previous_) {
      travelled_blind_ += (T->translation() - T_previous_->translation()).norm();
      turned_blind_ += Eigen::AngleAxisd(T_previous_->linear().transpose() * T->linear()).angle();
    }
    out.reason = lost_reason_;
    out.time_since_seen = last_seen_ >= 0 ? stamp - last_seen_ : -1.0;
    estimate(frames_.back(), out);
    // detection is never gated off: every frame while there is no estimate or it says in
    // view, at blind_detection_period while it says out of view or behind (the estimate
    // may be wrong; the detector's cost decides the rate)
    const bool expected_in_view = out.status == TargetStatus::kEstimated && inView(out.corners);
    const bool no_estimate = out.status == TargetStatus::kLost;
    if (no_estimate || expected_in_view || stamp - last_blind_request_ >= params_.blind_detection_period) {
      out.request_detection = true;
      if (!(no_estimate || expected_in_view)) last_blind_request_ = stamp;
    }
  }
  T_previous_ = T;
  if (estimator_->planeKnown() && T) {
    out.plane_known = true;
    out.plane = estimator_->planeInCamera(*T);
  }
  out.poster = size_.model();
  out.size_source = size_.source();
  out.scale_sigma = params_.estimation == EstimationMethod::kPosterModel ? size_.scaleSigma() : kHomographyScaleSigma;
  out.last_detection_stamp = last_detection_stamp_;
  out.events = std::move(events);
  fillNormalized(out);
  return out;
}

}  // namespace vs_nav_perception
