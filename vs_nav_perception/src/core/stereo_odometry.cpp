#include "vs_nav_perception/stereo_odometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "vs_nav_perception/stereo_features.h"
#include "vs_nav_perception/stereo_window.h"

namespace vs_nav_perception {

namespace {

Vec2 toVec(const cv::Point2f& p) { return Vec2(p.x, p.y); }

}  // namespace

StereoOdometry::StereoOdometry(const StereoCamera& camera, const StereoOdometryParams& params,
                               const std::optional<Pose3>& T_base_cam)
    : camera_(camera), p_(params), rng_(params.seed) {
  std::string err = validate(camera_) + validate(p_);
  if (T_base_cam && !T_base_cam->matrix().allFinite()) err += "non-finite camera mounting; ";
  if (!err.empty()) throw std::invalid_argument("bad stereo odometry parameters: " + err);
  if (T_base_cam) {
    const PlanarPrior prior = planarPriorOf(p_, *T_base_cam);
    if (prior.active()) prior_ = prior;
  }
}

void StereoOdometry::reset() {
  keys_.clear();
  pending_.reset();
  prev_ = Pair{};
  T_key_prev_ = last_motion_ = key_correction_ = T_key_prev_pub_ = Pose3::Identity();
  rng_.seed(p_.seed);
}

void StereoOdometry::makeKey(const Pair& pair, const Pose3& T_window_cam, bool keep_window) {
  if (!keep_window) {
    keys_.clear();
    pending_.reset();
  }
  // the older key pairs the new one is refined against (at the next pair): window_keys of
  // them; none when the refinement is off
  const std::size_t older = p_.window_keys > 1 ? static_cast<std::size_t>(p_.window_keys) : 0;
  if (keys_.size() > older) keys_.erase(keys_.begin(), keys_.begin() + static_cast<long>(keys_.size() - older));
  KeyPair k;
  k.id = next_key_id_++;
  k.pair = pair;
  k.T_window_cam = T_window_cam;
  key_inliers_ = 0;
  T_key_prev_ = key_correction_ = T_key_prev_pub_ = Pose3::Identity();
  const std::vector<cv::Point2f> pts = detectBucketed(pair.left, p_);
  std::vector<cv::Point2f> right;
  const std::vector<int> kept = stereoLeg(pair.pyr_left, pair.pyr_right, pair.right, pts, p_, disparity_guess_, right);
  std::vector<float> disparities;
  for (int i : kept) {
    const auto& l = pts[static_cast<std::size_t>(i)];
    const auto& r = right[static_cast<std::size_t>(i)];
    k.left.push_back(l);
    k.right.push_back(r);
    k.points.push_back(triangulate(camera_, toVec(l), toVec(r)));  // (B.36)
    disparities.push_back(l.x - r.x);
  }
  k.sightings.resize(k.points.size());
  if (!disparities.empty()) {
    std::nth_element(disparities.begin(), disparities.begin() + disparities.size() / 2, disparities.end());
    disparity_guess_ = disparities[disparities.size() / 2];
  }
  keys_.push_back(std::move(k));
}

void StereoOdometry::circleMatch(const KeyPair& key, const Pair& cur, const Pose3& T_key_pred,
                                 std::vector<CircleMatch>& matches, std::vector<int>& ids) const {
  matches.clear();
  ids.clear();
  const cv::Size win(p_.klt_window, p_.klt_window);
  const Pose3 T_pred_key = T_key_pred.inverse();
  std::vector<cv::Point2f> kl, kr, rc;
  std::vector<int> idx;
  for (std::size_t i = 0; i < key.points.size(); ++i) {
    const Vec3 Y = T_pred_key * key.points[i];
    if (!(Y.z() > 0.1)) continue;
    const Vec2 r = projectRight(camera_, Y);
    idx.push_back(static_cast<int>(i));
    kl.push_back(key.left[i]);
    kr.push_back(key.right[i]);
    rc.emplace_back(static_cast<float>(r.x()), static_cast<float>(r.y()));
  }
  if (kl.empty()) return;
  // the circle (Fig. B.2): left_key -> right_key (the key pair's match) -> right_cur ->
  // left_cur -> left_key
  std::vector<uchar> st2, st3, st4;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(key.pair.pyr_right, cur.pyr_right, kr, rc, st2, err, win, p_.klt_levels, trackingTermination(),
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  std::vector<cv::Point2f> lc(rc.size());
  for (std::size_t i = 0; i < rc.size(); ++i) lc[i] = cv::Point2f(rc[i].x + (kl[i].x - kr[i].x), rc[i].y);
  cv::calcOpticalFlowPyrLK(cur.pyr_right, cur.pyr_left, rc, lc, st3, err, win, p_.stereo_levels, trackingTermination(),
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  std::vector<cv::Point2f> back = kl;
  cv::calcOpticalFlowPyrLK(cur.pyr_left, key.pair.pyr_left, lc, back, st4, err, win, p_.klt_levels, trackingTermination(),
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  const double tol2 = p_.circle_tolerance * p_.circle_tolerance;
  for (std::size_t i = 0; i < kl.size(); ++i) {
    if (!st2[i] || !st3[i] || !st4[i]) continue;
    if (!insideImage(cur.left, rc[i]) || !insideImage(cur.left, lc[i]) || !stereoConstraintsHold(p_, lc[i], rc[i])) continue;
    const double dx = back[i].x - kl[i].x, dy = back[i].y - kl[i].y;
    if (dx * dx + dy * dy > tol2) continue;
    matches.push_back(CircleMatch{toVec(kl[i]), toVec(kr[i]), toVec(rc[i]), toVec(lc[i])});
    ids.push_back(idx[i]);
  }
}

void StereoOdometry::refineNewKey(const PendingRefinement& pending, StereoFrame& f) {
  const Pair& cur = keys_.back().pair;
  const Pose3 T_window_cur = keys_.back().T_window_cam;  // the fit's
  const int n_keys = static_cast<int>(keys_.size()) - 1;  // the window without the new key pair
  std::vector<Pose3> poses;
  std::unordered_map<long, int> index_of;  // key id -> index in poses
  for (int j = 0; j < n_keys; ++j) {
    poses.push_back(keys_[static_cast<std::size_t>(j)].T_window_cam);
    index_of[keys_[static_cast<std::size_t>(j)].id] = j;
  }
  // the new pair's sightings of each key pair's points: the key pair's from the fit's
  // inliers, the older ones' by their own circles, gated at the fit's pose
  std::vector<WindowPoint> points;
  std::vector<std::pair<int, int>> origin;  // (key index, point) of each window point
  auto addPoint = [&](int j, int i, const CircleMatch& m) {
    const KeyPair& k = keys_[static_cast<std::size_t>(j)];
    WindowPoint w;
    w.X = k.T_window_cam * k.points[static_cast<std::size_t>(i)];
    w.seen.push_back({j, toVec(k.left[static_cast<std::size_t>(i)]), toVec(k.right[static_cast<std::size_t>(i)])});
    for (const Sighting& s : k.sightings[static_cast<std::size_t>(i)]) {
      const auto it = index_of.find(s.key_id);
      if (it != index_of.end()) w.seen.push_back({it->second, s.left, s.right});
    }
    w.seen.push_back({-1, m.left_cur, m.right_cur});
    points.push_back(std::move(w));
    origin.emplace_back(j, i);
  };
  for (int k : pending.inliers)
    addPoint(n_keys - 1, pending.ids[static_cast<std::size_t>(k)], pending.matches[static_cast<std::size_t>(k)]);
  int older = 0;
  std::vector<CircleMatch> m;
  std::vector<int> mid;
  for (int j = 0; j + 1 < n_keys; ++j) {
    const KeyPair& k = keys_[static_cast<std::size_t>(j)];
    const Pose3 T_key_cur = k.T_window_cam.inverse() * T_window_cur;
    circleMatch(k, cur, T_key_cur, m, mid);
    const Pose3 T_cur_key = T_key_cur.inverse();
    int used = 0;
    for (std::size_t q = 0; q < m.size(); ++q) {
      const Vec3 Y = T_cur_key * k.points[static_cast<std::size_t>(mid[q])];
      if (!reprojectsWithin(camera_, Y, m[q].left_cur, m[q].right_cur, p_.window_gate)) continue;
      addPoint(j, mid[q], m[q]);
      ++used;
    }
    older += used > 0;
  }
  const double pixel_sigma = std::max(pending.rms, 0.05);
  const WindowRefinement r = refineInWindow(camera_, poses, points, T_window_cur, p_.inlier_threshold, p_.window_gate,
                                            p_.window_iterations, prior_ ? &*prior_ : nullptr, n_keys - 1, pixel_sigma);
  f.window_keys = 1 + older;
  f.window_points = r.points;
  if (r.ok) {
    f.refined = true;
    key_correction_ = T_window_cur.inverse() * r.T_window_new;
    // the prediction from the renewal's pair (the previous one) as if refined then
    last_motion_ = last_motion_ * key_correction_;
    keys_.back().T_window_cam = r.T_window_new;
    // the new key pair's sightings of the window's points, for the next refinements
    const long new_id = keys_.back().id;
    for (std::size_t q = 0; q < points.size(); ++q) {
      if (!r.inlier[q]) continue;
      const auto [j, i] = origin[q];
      const WindowObservation& o = points[q].seen.back();
      keys_[static_cast<std::size_t>(j)].sightings[static_cast<std::size_t>(i)].push_back({new_id, o.left, o.right});
    }
  }
  const std::size_t window = static_cast<std::size_t>(std::max(1, p_.window_keys));
  if (keys_.size() > window) keys_.erase(keys_.begin(), keys_.begin() + static_cast<long>(keys_.size() - window));
}

StereoFrame StereoOdometry::process(const cv::Mat& left, const cv::Mat& right, double stamp) {
  const auto t0 = std::chrono::steady_clock::now();
  StereoFrame f;
  auto refuse = [&](const std::string& why) {
    f.refused = true;
    f.reason = why;
    return f;
  };
  if (left.empty() || right.empty()) return refuse("empty image");
  if (left.type() != CV_8UC1 || right.type() != CV_8UC1) return refuse("images must be mono8");
  if (left.size() != right.size()) return refuse("left and right images differ in size");
  if (left.cols != camera_.width || left.rows != camera_.height)
    return refuse("image size " + std::to_string(left.cols) + "x" + std::to_string(left.rows) + " is not the calibration's " +
                  std::to_string(camera_.width) + "x" + std::to_string(camera_.height));
  if (!std::isfinite(stamp)) return refuse("non-finite stamp");
  if (!keys_.empty() && !(stamp > prev_.stamp)) return refuse("stamp not after the previous pair's");

  Pair cur;
  cur.left = left.clone();
  cur.right = right.clone();
  cur.stamp = stamp;
  const cv::Size win(p_.klt_window, p_.klt_window);
  const int levels = std::max(p_.klt_levels, p_.stereo_levels);
  cv::buildOpticalFlowPyramid(cur.left, cur.pyr_left, win, levels);
  cv::buildOpticalFlowPyramid(cur.right, cur.pyr_right, win, levels);
  auto finish = [&]() {
    f.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return f;
  };
  if (keys_.empty()) {
    makeKey(cur, Pose3::Identity(), false);
    prev_ = std::move(cur);
    f.first = f.trusted = f.new_key = true;
    f.features = static_cast<int>(keys_.back().points.size());
    f.reason = "first pair";
    return finish();
  }
  // the key pair made at the previous pair, refined now (its renewal's pair stayed cheap)
  if (pending_) {
    const PendingRefinement pending = std::move(*pending_);
    pending_.reset();
    refineNewKey(pending, f);
  }
  const KeyPair& key = keys_.back();
  f.dt = stamp - prev_.stamp;
  f.features = static_cast<int>(key.points.size());
  // not trusted: the key pair cannot be matched any more, this pair is the next one (the
  // trajectory anchors it where the held velocity puts it; the window starts again)
  auto untrusted = [&](const std::string& why, bool renew_key) {
    f.reason = why;
    last_motion_ = Pose3::Identity();
    if (renew_key) {
      makeKey(cur, Pose3::Identity(), false);
      f.new_key = true;
    }
    prev_ = std::move(cur);
    return finish();
  };
  if (cv::norm(cur.left, prev_.left, cv::NORM_INF) == 0 && cv::norm(cur.right, prev_.right, cv::NORM_INF) == 0)
    return untrusted("frozen camera: the pair is identical to the previous one", false);
  if (key.points.size() < 3)
    return untrusted("too few features in the key pair (" + std::to_string(key.points.size()) + "): textureless view", true);
  if (f.dt > p_.max_dt) return untrusted("pairs " + std::to_string(f.dt) + " s apart (max_dt)", true);

  // where the key points should be now: constant velocity from the previous pair
  std::vector<CircleMatch> matches;
  std::vector<int> ids;
  circleMatch(key, cur, T_key_prev_ * last_motion_, matches, ids);
  f.circle_matches = static_cast<int>(matches.size());
  if (matches.size() < 3) return untrusted("too few circle matches (" + std::to_string(matches.size()) + ")", true);

  // the motion from the key pair (B.39)
  f.motion = estimateMotion(camera_, matches, p_, rng_, prior_ ? &*prior_ : nullptr);
  f.inliers = static_cast<int>(f.motion.inliers.size());
  f.rms = f.motion.rms;
  if (!f.motion.ok) return untrusted("the motion fit did not converge", true);
  if (f.inliers < p_.min_inliers)
    return untrusted("too few inliers (" + std::to_string(f.inliers) + " < " + std::to_string(p_.min_inliers) + ")", true);
  if (f.inliers < p_.min_inlier_ratio * f.circle_matches)
    return untrusted("inlier ratio " + std::to_string(f.inliers) + "/" + std::to_string(f.circle_matches) +
                         " below min_inlier_ratio",
                     true);
  const Pose3 fit_step = T_key_prev_.inverse() * f.motion.T_prev_cur;
  if (fit_step.translation().norm() > p_.max_speed * f.dt ||
      Eigen::AngleAxisd(fit_step.linear()).angle() > p_.max_turn_rate * f.dt)
    return untrusted("implausible motion (faster than max_speed / max_turn_rate)", true);
  f.trusted = true;
  f.T_key_cur = key_correction_ * f.motion.T_prev_cur;
  f.T_prev_cur = T_key_prev_pub_.inverse() * f.T_key_cur;
  last_motion_ = fit_step;
  // renew the key pair when the overlap shrinks; the new one refined against the window
  if (key_inliers_ == 0) key_inliers_ = f.inliers;
  const bool renew = f.inliers < p_.key_min_inlier_ratio * key_inliers_ ||
                     f.motion.T_prev_cur.translation().norm() > p_.key_max_distance ||
                     Eigen::AngleAxisd(f.motion.T_prev_cur.linear()).angle() > p_.key_max_angle;
  if (renew) {
    const Pose3 T_window_cur = key.T_window_cam * f.motion.T_prev_cur;  // (key is gone after makeKey)
    PendingRefinement pending{std::move(matches), std::move(ids), f.motion.inliers, f.motion.rms};
    makeKey(cur, T_window_cur, true);
    if (p_.window_keys > 1 && keys_.size() > 1) pending_ = std::move(pending);
    f.new_key = true;
  } else {
    T_key_prev_ = f.motion.T_prev_cur;
    T_key_prev_pub_ = f.T_key_cur;
  }
  prev_ = std::move(cur);
  return finish();
}

}  // namespace vs_nav_perception
