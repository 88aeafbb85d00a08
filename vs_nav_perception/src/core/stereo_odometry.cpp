#include "vs_nav_perception/stereo_odometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include <Eigen/Cholesky>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace vs_nav_perception {
namespace {

Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

Mat3 expSO3(const Vec3& w) {
  const double a = w.norm();
  if (a < 1e-12) return Mat3::Identity() + skew(w);
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

Vec3 logSO3(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Vec2 toVec(const cv::Point2f& p) { return Vec2(p.x, p.y); }

}  // namespace

std::string validate(const StereoCamera& c) {
  std::ostringstream os;
  if (!(c.fx > 0) || !(c.fy > 0)) os << "focal lengths must be > 0 px; ";
  if (c.width <= 0 || c.height <= 0) os << "image size must be > 0 px; ";
  else if (!(c.cx >= 0 && c.cx < c.width && c.cy >= 0 && c.cy < c.height)) os << "principal point outside the image; ";
  if (!(c.baseline > 0) || !std::isfinite(c.baseline))
    os << "baseline must be > 0 m (right camera_info P[3] = -fx * baseline); ";
  return os.str();
}

std::string validate(const StereoOdometryParams& p) {
  std::ostringstream os;
  if (p.bucket_cols < 1 || p.bucket_rows < 1 || p.features_per_bucket < 1) os << "buckets and features_per_bucket must be >= 1; ";
  if (!(p.feature_quality > 0 && p.feature_quality < 1)) os << "feature_quality must be in (0, 1); ";
  if (!(p.feature_min_distance >= 1)) os << "feature_min_distance must be >= 1 px; ";
  if (p.border < 0) os << "border must be >= 0 px; ";
  if (p.klt_window < 5 || p.klt_window % 2 == 0) os << "klt_window must be odd and >= 5 px; ";
  if (p.klt_levels < 0 || p.stereo_levels < 0 || p.klt_levels > 8 || p.stereo_levels > 8) os << "pyramid levels must be in [0, 8]; ";
  if (!(p.max_row_error > 0)) os << "max_row_error must be > 0 px; ";
  if (!(p.min_disparity > 0) || !(p.max_disparity > p.min_disparity)) os << "need 0 < min_disparity < max_disparity (px); ";
  if (!(p.circle_tolerance > 0)) os << "circle_tolerance must be > 0 px; ";
  if (p.ransac_iterations < 1 || p.gauss_newton_iterations < 1) os << "ransac_iterations and gauss_newton_iterations must be >= 1; ";
  if (!(p.inlier_threshold > 0)) os << "inlier_threshold must be > 0 px; ";
  if (p.min_inliers < 3) os << "min_inliers must be >= 3; ";
  if (!(p.min_inlier_ratio >= 0 && p.min_inlier_ratio <= 1)) os << "min_inlier_ratio must be in [0, 1]; ";
  if (!(p.max_speed > 0) || !(p.max_turn_rate > 0) || !(p.max_dt > 0)) os << "max_speed, max_turn_rate and max_dt must be > 0; ";
  if (!(p.planar_height_sigma >= 0 && p.planar_tilt_sigma >= 0 && p.planar_lateral_sigma >= 0) ||
      !std::isfinite(p.planar_height_sigma + p.planar_tilt_sigma + p.planar_lateral_sigma))
    os << "planar_height_sigma, planar_tilt_sigma and planar_lateral_sigma must be >= 0 (0 = off); ";
  if (p.window_keys < 1 || p.window_keys > 20) os << "window_keys must be in [1, 20] (1 = no windowed refinement); ";
  if (!(p.window_gate > 0)) os << "window_gate must be > 0 px; ";
  if (p.window_iterations < 1) os << "window_iterations must be >= 1; ";
  return os.str();
}

std::string stereoCameraFromProjections(const double* Pl, const double* Pr, int width, int height, StereoCamera& c) {
  if (Pl[0] != Pr[0] || Pl[5] != Pr[5] || Pl[2] != Pr[2] || Pl[6] != Pr[6])
    return "left and right projection matrices differ in fx, fy, cx or cy (not a rectified pair)";
  c.fx = Pl[0];
  c.fy = Pl[5];
  c.cx = Pl[2];
  c.cy = Pl[6];
  c.width = width;
  c.height = height;
  c.baseline = c.fx > 0 ? -Pr[3] / c.fx : 0.0;  // right P[3] = -fx * baseline
  return validate(c);
}

Vec3 triangulate(const StereoCamera& c, const Vec2& l, const Vec2& r) {
  const double d = l.x() - r.x();  // the parallax u_lp - u_rp
  const double Z = c.fx * c.baseline / d;  // (B.36)
  const double v = 0.5 * (l.y() + r.y());
  return Vec3((l.x() - c.cx) * Z / c.fx, (v - c.cy) * Z / c.fy, Z);
}

Vec2 projectLeft(const StereoCamera& c, const Vec3& X) {
  return Vec2(c.fx * X.x() / X.z() + c.cx, c.fy * X.y() / X.z() + c.cy);  // (B.37), d = 0
}

Vec2 projectRight(const StereoCamera& c, const Vec3& X) {
  return Vec2(c.fx * (X.x() - c.baseline) / X.z() + c.cx, c.fy * X.y() / X.z() + c.cy);  // (B.37)-(B.38), d = b
}

bool reprojectsWithin(const StereoCamera& c, const Vec3& Y, const Vec2& left, const Vec2& right, double threshold) {
  const double t2 = threshold * threshold;
  return Y.z() > 1e-3 && (projectLeft(c, Y) - left).squaredNorm() < t2 && (projectRight(c, Y) - right).squaredNorm() < t2;
}

Eigen::Vector4d PlanarPrior::residuals(const Pose3& C) const {
  const Pose3 M = T_base_cam * C * T_base_cam.inverse();  // base_link's motion
  const double half = 0.5 * std::atan2(M(1, 0), M(0, 0));
  Eigen::Vector4d r = Eigen::Vector4d::Zero();
  if (height_sigma > 0) r(0) = M.translation().z() / height_sigma;
  if (tilt_sigma > 0) {
    r(1) = M(1, 2) / tilt_sigma;  // roll: the z axis leaning sideways
    r(2) = M(0, 2) / tilt_sigma;  // pitch
  }
  // sideways of the chord of an arc turning by 2·half (no slip)
  if (lateral_sigma > 0) r(3) = (-std::sin(half) * M.translation().x() + std::cos(half) * M.translation().y()) / lateral_sigma;
  return r;
}

PlanarPrior planarPriorOf(const StereoOdometryParams& p, const Pose3& T_base_cam) {
  PlanarPrior prior;
  prior.T_base_cam = T_base_cam;
  prior.height_sigma = p.planar_height_sigma;
  prior.tilt_sigma = p.planar_tilt_sigma;
  prior.lateral_sigma = p.planar_lateral_sigma;
  return prior;
}

bool refineMotion(const StereoCamera& c, const std::vector<Vec3>& X, const std::vector<Vec2>& left,
                  const std::vector<Vec2>& right, int iterations, Pose3& T, Mat6* JtJ_out, double* sse_out,
                  const PlanarPrior* prior, double pixel_sigma) {
  // T = T_prev_cur = (Rm, tm); a previous point X is at Y = Rmᵀ (X - tm) in the current
  // left camera. Perturbation tm' = tm + δt, Rm' = exp(δω) Rm:
  //   dY/dδt = -Rmᵀ, dY/dδω = Rmᵀ [X - tm]×
  const std::size_t n = X.size();
  if (n < 3 || left.size() != n || right.size() != n) return false;
  Mat6 JtJ;
  Vec6 Jtr;
  double sse = 0;
  for (int it = 0; it <= iterations; ++it) {
    JtJ.setZero();
    Jtr.setZero();
    sse = 0;
    const Mat3 Rt = T.linear().transpose();
    const Vec3 tm = T.translation();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 D = X[i] - tm;
      const Vec3 Y = Rt * D;
      if (!(Y.z() > 1e-3)) return false;
      Eigen::Matrix<double, 3, 6> dY;
      dY.leftCols<3>() = -Rt;
      dY.rightCols<3>() = Rt * skew(D);
      const double iz = 1.0 / Y.z(), iz2 = iz * iz;
      Eigen::Matrix<double, 2, 3> Pl, Pr;
      Pl << c.fx * iz, 0, -c.fx * Y.x() * iz2, 0, c.fy * iz, -c.fy * Y.y() * iz2;
      Pr << c.fx * iz, 0, -c.fx * (Y.x() - c.baseline) * iz2, 0, c.fy * iz, -c.fy * Y.y() * iz2;
      const Vec2 rl = projectLeft(c, Y) - left[i], rr = projectRight(c, Y) - right[i];  // (B.39)
      const Eigen::Matrix<double, 2, 6> Jl = Pl * dY, Jr = Pr * dY;
      JtJ.noalias() += Jl.transpose() * Jl + Jr.transpose() * Jr;
      Jtr.noalias() += Jl.transpose() * rl + Jr.transpose() * rr;
      sse += rl.squaredNorm() + rr.squaredNorm();
    }
    if (prior && prior->active()) {
      // the prior's residuals in pixel units; its Jacobian by central differences on the same
      // perturbation as the image terms'
      const Eigen::Vector4d r0 = prior->residuals(T);
      Eigen::Matrix<double, 4, 6> Jp;
      const double h = 1e-6;
      for (int k = 0; k < 6; ++k) {
        Pose3 Tp = T, Tm = T;
        Vec6 d = Vec6::Zero();
        d(k) = h;
        Tp.translation() += d.head<3>();
        Tp.linear() = expSO3(d.tail<3>()) * T.linear();
        Tm.translation() -= d.head<3>();
        Tm.linear() = expSO3(-d.tail<3>()) * T.linear();
        Jp.col(k) = (prior->residuals(Tp) - prior->residuals(Tm)) / (2 * h);
      }
      const double w = pixel_sigma * pixel_sigma;
      JtJ.noalias() += w * Jp.transpose() * Jp;
      Jtr.noalias() += w * Jp.transpose() * r0;
    }
    if (it == iterations) break;
    const Eigen::LDLT<Mat6> ldlt(JtJ);
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return false;
    const Vec6 delta = -ldlt.solve(Jtr);  // (B.32)
    if (!delta.allFinite()) return false;
    T.translation() += delta.head<3>();
    T.linear() = expSO3(delta.tail<3>()) * T.linear();
    if (delta.squaredNorm() < 1e-16) {
      // converged: one more pass for the Jacobian at the solution
      iterations = it + 1;
    }
  }
  if (JtJ_out) *JtJ_out = JtJ;
  if (sse_out) *sse_out = sse;
  return T.matrix().allFinite();
}

MotionFit estimateMotion(const StereoCamera& c, const std::vector<CircleMatch>& m, const StereoOdometryParams& p,
                         std::mt19937& rng, const PlanarPrior* prior) {
  MotionFit fit;
  const int n = static_cast<int>(m.size());
  if (n < 3) return fit;
  std::vector<Vec3> X(n);
  std::vector<Vec2> L(n), R(n);
  for (int i = 0; i < n; ++i) {
    X[i] = triangulate(c, m[i].left_prev, m[i].right_prev);
    L[i] = m[i].left_cur;
    R[i] = m[i].right_cur;
  }
  auto inliersOf = [&](const Pose3& T) {
    std::vector<int> in;
    const Mat3 Rt = T.linear().transpose();
    for (int i = 0; i < n; ++i)
      if (reprojectsWithin(c, Rt * (X[i] - T.translation()), L[i], R[i], p.inlier_threshold)) in.push_back(i);
    return in;
  };
  // RANSAC: minimal sets of 3, each fitted from no motion
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::vector<int> best;
  for (int k = 0; k < p.ransac_iterations; ++k) {
    int a = pick(rng), b = pick(rng), d = pick(rng);
    if (a == b || a == d || b == d) continue;
    Pose3 T = Pose3::Identity();
    if (!refineMotion(c, {X[a], X[b], X[d]}, {L[a], L[b], L[d]}, {R[a], R[b], R[d]}, 5, T)) continue;
    auto in = inliersOf(T);
    if (in.size() > best.size()) best.swap(in);
    if (static_cast<int>(best.size()) > 0.9 * n) break;  // hardly any outliers left to find
  }
  if (best.size() < 3) return fit;
  // all inliers, twice (the set may grow once the motion is refined); the second time with
  // the prior, weighed by the first fit's pixel residuals
  Pose3 T = Pose3::Identity();
  Mat6 JtJ;
  double sse = 0;
  for (int round = 0; round < 2; ++round) {
    std::vector<Vec3> Xi;
    std::vector<Vec2> Li, Ri;
    for (int i : best) Xi.push_back(X[i]), Li.push_back(L[i]), Ri.push_back(R[i]);
    const int dof0 = 4 * static_cast<int>(best.size()) - 6;
    const double pixel_sigma = dof0 > 0 ? std::max(std::sqrt(sse / dof0), 0.05) : 1.0;
    if (!refineMotion(c, Xi, Li, Ri, p.gauss_newton_iterations, T, &JtJ, &sse, round == 1 ? prior : nullptr, pixel_sigma))
      return fit;
    if (round == 0) {
      auto in = inliersOf(T);
      if (in.size() < 3) return fit;
      best.swap(in);
    }
  }
  const int dof = 4 * static_cast<int>(best.size()) - 6;
  const double sigma2 = dof > 0 ? std::max(sse / dof, 1e-4) : 1.0;  // px², floored at 0.01 px
  const Eigen::LDLT<Mat6> ldlt(JtJ);
  fit.covariance = sigma2 * ldlt.solve(Mat6::Identity());
  fit.T_prev_cur = T;
  fit.inliers = best;
  fit.rms = std::sqrt(sse / std::max(1, 4 * static_cast<int>(best.size())));
  fit.ok = fit.covariance.allFinite();
  return fit;
}

// ---- features and the stereo legs ----------------------------------------------------------

std::vector<cv::Point2f> detectBucketed(const cv::Mat& image, const StereoOdometryParams& p) {
  const int max_total = p.bucket_cols * p.bucket_rows * p.features_per_bucket;
  std::vector<cv::Point2f> all;
  cv::Mat mask = cv::Mat::zeros(image.size(), CV_8U);
  const int b = p.border;
  if (image.cols > 2 * b && image.rows > 2 * b) mask(cv::Rect(b, b, image.cols - 2 * b, image.rows - 2 * b)).setTo(255);
  cv::goodFeaturesToTrack(image, all, 8 * max_total, p.feature_quality, p.feature_min_distance, mask, 5);
  std::vector<int> count(static_cast<std::size_t>(p.bucket_cols * p.bucket_rows), 0);
  std::vector<cv::Point2f> out;
  out.reserve(static_cast<std::size_t>(max_total));
  for (const auto& q : all) {
    const int bx = std::min(p.bucket_cols - 1, static_cast<int>(q.x * p.bucket_cols / image.cols));
    const int by = std::min(p.bucket_rows - 1, static_cast<int>(q.y * p.bucket_rows / image.rows));
    int& k = count[static_cast<std::size_t>(by * p.bucket_cols + bx)];
    if (k < p.features_per_bucket) {
      ++k;
      out.push_back(q);
    }
  }
  return out;
}

namespace {

bool stereoOk(const StereoOdometryParams& p, const cv::Point2f& l, const cv::Point2f& r) {
  const double d = l.x - r.x;
  return std::abs(l.y - r.y) <= p.max_row_error && d >= p.min_disparity && d <= p.max_disparity;
}

bool inside(const cv::Mat& im, const cv::Point2f& q) { return q.x >= 0 && q.y >= 0 && q.x <= im.cols - 1 && q.y <= im.rows - 1; }

const cv::TermCriteria kTerm(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);

/// left -> right along the rows, on pyramids, from `guess` px of disparity
std::vector<int> stereoLeg(const std::vector<cv::Mat>& pl, const std::vector<cv::Mat>& pr, const cv::Mat& right,
                           const std::vector<cv::Point2f>& pts, const StereoOdometryParams& p, float guess,
                           std::vector<cv::Point2f>& out) {
  out.resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) out[i] = cv::Point2f(std::max(0.0f, pts[i].x - guess), pts[i].y);
  std::vector<int> kept;
  if (pts.empty()) return kept;
  std::vector<uchar> st;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(pl, pr, pts, out, st, err, cv::Size(p.klt_window, p.klt_window), p.stereo_levels, kTerm,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (st[i] && inside(right, out[i]) && stereoOk(p, pts[i], out[i])) kept.push_back(static_cast<int>(i));
  return kept;
}

}  // namespace

std::vector<int> matchStereo(const cv::Mat& left, const cv::Mat& right, const std::vector<cv::Point2f>& points,
                             const StereoOdometryParams& p, float disparity_guess, std::vector<cv::Point2f>& right_points) {
  std::vector<cv::Mat> pl, pr;
  const cv::Size win(p.klt_window, p.klt_window);
  cv::buildOpticalFlowPyramid(left, pl, win, p.stereo_levels);
  cv::buildOpticalFlowPyramid(right, pr, win, p.stereo_levels);
  return stereoLeg(pl, pr, right, points, p, disparity_guess, right_points);
}

// ---- the front end -----------------------------------------------------------------------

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
  cv::calcOpticalFlowPyrLK(key.pair.pyr_right, cur.pyr_right, kr, rc, st2, err, win, p_.klt_levels, kTerm,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  std::vector<cv::Point2f> lc(rc.size());
  for (std::size_t i = 0; i < rc.size(); ++i) lc[i] = cv::Point2f(rc[i].x + (kl[i].x - kr[i].x), rc[i].y);
  cv::calcOpticalFlowPyrLK(cur.pyr_right, cur.pyr_left, rc, lc, st3, err, win, p_.stereo_levels, kTerm,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  std::vector<cv::Point2f> back = kl;
  cv::calcOpticalFlowPyrLK(cur.pyr_left, key.pair.pyr_left, lc, back, st4, err, win, p_.klt_levels, kTerm,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  const double tol2 = p_.circle_tolerance * p_.circle_tolerance;
  for (std::size_t i = 0; i < kl.size(); ++i) {
    if (!st2[i] || !st3[i] || !st4[i]) continue;
    if (!inside(cur.left, rc[i]) || !inside(cur.left, lc[i]) || !stereoOk(p_, lc[i], rc[i])) continue;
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

// ---- the wheel odometry's poses ------------------------------------------------------------

void PoseHistory::add(double stamp, const Pose3& pose) {
  if (!std::isfinite(stamp) || !pose.matrix().allFinite()) return;
  if (!poses_.empty() && stamp < poses_.back().first) return;
  poses_.emplace_back(stamp, pose);
  if (poses_.size() > capacity_) poses_.erase(poses_.begin(), poses_.begin() + static_cast<long>(poses_.size() - capacity_));
}

std::optional<Pose3> PoseHistory::at(double t) const {
  const auto p = stampedAt(t);
  return p ? std::optional<Pose3>(p->pose) : std::nullopt;
}

std::optional<StampedPose3> PoseHistory::stampedAt(double t) const {
  const auto after = std::upper_bound(poses_.begin(), poses_.end(), t,
                                      [](double v, const std::pair<double, Pose3>& p) { return v < p.first; });
  if (after == poses_.begin()) return std::nullopt;
  const auto& before = *std::prev(after);
  if (after != poses_.end() && after->first - before.first <= max_gap_) {
    const double u = (t - before.first) / (after->first - before.first);
    Pose3 T = Pose3::Identity();
    T.translation() = (1 - u) * before.second.translation() + u * after->second.translation();
    T.linear() = Eigen::Quaterniond(before.second.linear()).slerp(u, Eigen::Quaterniond(after->second.linear())).toRotationMatrix();
    return StampedPose3{t, T};
  }
  if (t - before.first <= max_extrapolation_) return StampedPose3{before.first, before.second};
  return std::nullopt;
}

// ---- the wheel odometry's systematic errors -----------------------------------------------

namespace {

/// base_link's planar motion as an arc: signed distance along it, heading change
std::pair<double, double> arcOf(const Pose3& M) {
  const double yaw = std::atan2(M(1, 0), M(0, 0));
  const Vec3 t = M.translation();
  const double d = std::hypot(t.x(), t.y());
  // forwards when the chord points ahead of the mid-heading
  const double along = std::cos(yaw / 2) * t.x() + std::sin(yaw / 2) * t.y();
  return {along < 0 ? -d : d, yaw};
}

}  // namespace

std::string validate(const WheelCalibrationParams& p) {
  std::ostringstream os;
  if (!(p.memory > 0) || !std::isfinite(p.memory)) os << "bridge_calibration/memory must be > 0 s; ";
  if (!(p.min_turn >= 0) || !(p.min_distance >= 0)) os << "bridge_calibration/min_turn and min_distance must be >= 0; ";
  if (!(p.max_correction >= 0 && p.max_correction < 0.5)) os << "bridge_calibration/max_correction must be in [0, 0.5); ";
  return os.str();
}

WheelCalibration::WheelCalibration(const Params& p) : p_(p) {
  const std::string err = validate(p_);
  if (!err.empty()) throw std::invalid_argument("wheel calibration: " + err);
}

void WheelCalibration::add(const Pose3& wheel, const Pose3& vo, double dt) {
  if (!(dt > 0) || !wheel.matrix().allFinite() || !vo.matrix().allFinite()) return;
  const auto [ds_w, th_w] = arcOf(wheel);
  const auto [ds_v, th_v] = arcOf(vo);
  const double keep = std::exp(-dt / p_.memory);
  dd_ = keep * dd_ + ds_w * ds_w;
  dv_ = keep * dv_ + ds_w * ds_v;
  const Eigen::Vector2d x(th_w, std::abs(ds_w));
  A_ = keep * A_ + x * x.transpose();
  b_ = keep * b_ + x * th_v;
  turned_ = keep * turned_ + std::abs(th_w);
  driven_ = keep * driven_ + std::abs(ds_w);
}

double WheelCalibration::distanceScale() const {
  if (driven_ < p_.min_distance || !(dd_ > 0)) return 1.0;
  return std::clamp(dv_ / dd_, 1.0 - p_.max_correction, 1.0 + p_.max_correction);
}

Eigen::Vector2d WheelCalibration::turnModel() const {
  const bool turns = turned_ >= p_.min_turn, drives = driven_ >= p_.min_distance;
  Eigen::Vector2d c(1.0, 0.0);
  if (turns && drives) {
    c = A_.ldlt().solve(b_);
    if (!c.allFinite()) c = Eigen::Vector2d(1.0, 0.0);
  } else if (turns && A_(0, 0) > 0) {
    c(0) = b_(0) / A_(0, 0);  // turns only: the scale alone
  } else if (drives && A_(1, 1) > 0) {
    c(1) = (b_(1) - A_(0, 1)) / A_(1, 1);  // straight driving only: the drift alone (turns as they are)
  }
  c(0) = std::clamp(c(0), 1.0 - p_.max_correction, 1.0 + p_.max_correction);
  c(1) = std::clamp(c(1), -p_.max_correction, p_.max_correction);
  return c;
}

double WheelCalibration::turnScale() const { return turnModel()(0); }

double WheelCalibration::headingDrift() const { return turnModel()(1); }

Pose3 arcMotion(double distance, double yaw) {
  Pose3 M = Pose3::Identity();
  M.translation() = Vec3(distance * std::cos(yaw / 2), distance * std::sin(yaw / 2), 0.0);
  M.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  return M;
}

Pose3 WheelCalibration::correct(const Pose3& wheel) const {
  const auto [ds, th] = arcOf(wheel);
  const Eigen::Vector2d c = turnModel();
  return arcMotion(distanceScale() * ds, c(0) * th + c(1) * std::abs(ds));
}

std::string WheelCalibration::describe() const {
  std::ostringstream os;
  os.precision(4);
  os << "distance scale " << distanceScale() << ", turn scale " << turnScale() << ", heading drift " << headingDrift()
     << " rad/m";
  return os.str();
}

// ---- the trajectory ------------------------------------------------------------------------

StereoTrajectory::StereoTrajectory(const Pose3& T_base_cam, const Params& params)
    : T_base_cam_(T_base_cam), p_(params), calibration_(params.calibration) {
  if (!T_base_cam_.matrix().allFinite()) throw std::invalid_argument("stereo trajectory: non-finite camera mount");
  if (!(p_.hold_time >= 0) || !(p_.velocity_noise >= 0) || !(p_.bridge_noise >= 0))
    throw std::invalid_argument("stereo trajectory: hold_time, velocity_noise and bridge_noise must be >= 0");
  if (!(p_.heading_max_gap > 0) || !std::isfinite(p_.heading_max_gap))
    throw std::invalid_argument("stereo trajectory: heading_max_gap must be > 0 rad");
  if (!(p_.heading_gain > 0 && p_.heading_gain <= 1))
    throw std::invalid_argument("stereo trajectory: heading_gain must be in (0, 1]");
}

namespace {

/// A motion of the left camera as a motion of base_link, M = T_bc C T_bc⁻¹, and the map of
/// C's perturbation (δt, δω) onto M's: δM_t = R_bc δt + [M_R p_bc]× R_bc δω, δM_ω = R_bc δω
Pose3 baseMotion(const Pose3& T_bc, const Pose3& C, Mat6* A) {
  const Pose3 M = T_bc * C * T_bc.inverse();
  if (A) {
    const Mat3 Rbc = T_bc.linear();
    A->setZero();
    A->topLeftCorner<3, 3>() = Rbc;
    A->topRightCorner<3, 3>() = skew(M.linear() * T_bc.translation()) * Rbc;
    A->bottomRightCorner<3, 3>() = Rbc;
  }
  return M;
}

/// T = T0 M with covariances in odom axes about the robot: p = p0 + R0 M_t, R = R0 M_R
Mat6 composeCovariance(const Pose3& T0, const Mat6& cov0, const Pose3& M, const Mat6& cov_M) {
  const Mat3 R = T0.linear();
  Mat6 F = Mat6::Identity();
  F.topRightCorner<3, 3>() = -skew(R * M.translation());
  Mat6 G = Mat6::Zero();
  G.topLeftCorner<3, 3>() = R;
  G.bottomRightCorner<3, 3>() = R;
  return F * cov0 * F.transpose() + G * cov_M * G.transpose();
}

Pose3 orthonormal(Pose3 T) {
  T.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  return T;
}

}  // namespace

const StereoTrajectory::State& StereoTrajectory::add(const StereoFrame& f, double stamp,
                                                     const std::optional<Pose3>& wheel_pose,
                                                     const std::optional<StampedPose3>& heading) {
  if (f.refused) return s_;
  // the wheel odometry's motion since the previous pair
  std::optional<Pose3> wheel_motion;
  const bool wheel_ok = wheel_pose && wheel_pose->matrix().allFinite();
  if (wheel_ok && last_wheel_) wheel_motion = last_wheel_->inverse() * *wheel_pose;
  last_wheel_ = wheel_ok ? wheel_pose : std::nullopt;
  if (f.first || !started_) {
    started_ = true;
    vo_ = State{};
    vo_.stamp = stamp;
    vo_.trusted = true;
    vo_.reason = f.first ? "first pair: the origin" : f.reason;
    vo_.twist_covariance = Mat6::Identity() * (p_.velocity_noise * p_.velocity_noise);
    key_pose_ = Pose3::Identity();
    key_covariance_.setZero();
    last_trusted_ = stamp;
    output(vo_.T_odom_base, heading, true);
    return s_;
  }
  const double dt = stamp - vo_.stamp;
  if (!(dt > 0)) return s_;
  const Pose3 before = vo_.T_odom_base;
  if (f.trusted) {
    // from the key pair: its pose and covariance, composed with the fit's
    Mat6 A;
    const Pose3 M = baseMotion(T_base_cam_, f.T_key_cur, &A);
    const Mat6 cov_M = A * f.motion.covariance * A.transpose();
    vo_.T_odom_base = orthonormal(key_pose_ * M);
    vo_.pose_covariance = composeCovariance(key_pose_, key_covariance_, M, cov_M);
    const Pose3 step = before.inverse() * vo_.T_odom_base;
    if (p_.calibrate_wheel && wheel_motion) calibration_.add(*wheel_motion, step, dt);
    vo_.twist.head<3>() = step.translation() / dt;
    vo_.twist.tail<3>() = logSO3(step.linear()) / dt;
    // two fits from the same key pair, their errors taken as independent
    vo_.twist_covariance = 2.0 * cov_M / (dt * dt);
    vo_.trusted = true;
    vo_.holding = vo_.bridged = false;
    vo_.reason.clear();
    last_trusted_ = stamp;
  } else if (wheel_motion) {
    // not trusted, bridged by the wheel odometry's increment
    vo_.trusted = vo_.holding = false;
    vo_.bridged = true;
    const Pose3 M = p_.calibrate_wheel ? calibration_.correct(*wheel_motion) : *wheel_motion;
    const double e = p_.bridge_noise;
    Vec6 sd;
    sd.head<3>().setConstant(e * M.translation().norm() + 1e-4);
    sd.tail<3>().setConstant(e * Eigen::AngleAxisd(M.linear()).angle() + 1e-4);
    const Mat6 cov_M = sd.cwiseAbs2().asDiagonal();
    vo_.twist.head<3>() = M.translation() / dt;
    vo_.twist.tail<3>() = logSO3(M.linear()) / dt;
    vo_.twist_covariance = cov_M / (dt * dt);
    vo_.pose_covariance = composeCovariance(before, vo_.pose_covariance, M, cov_M);
    vo_.T_odom_base = orthonormal(before * M);
    vo_.reason = f.reason + (p_.calibrate_wheel ? " (bridged by the wheel odometry: " + calibration_.describe() + ")"
                                                : " (bridged by the wheel odometry)");
  } else {
    // not trusted: the last velocity for hold_time, then standstill; never a jump
    vo_.trusted = vo_.bridged = false;
    Pose3 M = Pose3::Identity();
    if (stamp - last_trusted_ <= p_.hold_time) {
      vo_.holding = true;
      M.translation() = vo_.twist.head<3>() * dt;
      M.linear() = expSO3(vo_.twist.tail<3>() * dt);
      vo_.reason = f.reason + " (holding the last velocity)";
    } else {
      vo_.holding = false;
      vo_.twist.setZero();
      vo_.reason = f.reason + " (held longer than hold_time: standstill assumed)";
    }
    vo_.twist_covariance += Mat6::Identity() * p_.velocity_noise * p_.velocity_noise * dt;
    vo_.pose_covariance = composeCovariance(before, vo_.pose_covariance, M, vo_.twist_covariance * dt * dt);
    vo_.T_odom_base = orthonormal(before * M);
  }
  if (f.new_key) {
    key_pose_ = vo_.T_odom_base;
    key_covariance_ = vo_.pose_covariance;
  }
  vo_.stamp = stamp;
  output(before, heading, false);
  return s_;
}

namespace {

double yawOf(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)); }
double wrapAngle(double a) { return std::remainder(a, 2 * M_PI); }
Mat3 yawRotation(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }
/// (m², rad²) of z, roll and pitch in 2-D mode: the floor's, known
constexpr double kFloorVariance = 1e-9;

/// base_link's motion M on the floor: its translation along the floor, its turn about the vertical
Pose3 floorMotion(const Pose3& M) {
  Pose3 F = Pose3::Identity();
  F.translation() = Vec3(M.translation().x(), M.translation().y(), 0.0);
  F.linear() = yawRotation(yawOf(M.linear()));
  return F;
}

}  // namespace

double StereoTrajectory::voYawAt(double t) const {
  if (t <= vo_yaws_.front().first) return vo_yaws_.front().second;
  if (t >= vo_yaws_.back().first) return vo_yaws_.back().second;
  const auto after = std::upper_bound(vo_yaws_.begin(), vo_yaws_.end(), t,
                                      [](double v, const std::pair<double, double>& p) { return v < p.first; });
  const auto before = std::prev(after);
  const double u = (t - before->first) / (after->first - before->first);
  return (1 - u) * before->second + u * after->second;
}

void StereoTrajectory::output(const Pose3& vo_before, const std::optional<StampedPose3>& fix, bool first) {
  constexpr std::size_t kYawHistory = 30;  // pairs: 2 s at 15 Hz, more than a fix lags
  const Pose3& vo = vo_.T_odom_base;
  if (first) vo_yaws_.clear();
  vo_yaws_.emplace_back(vo_.stamp, vo_yaws_.empty() ? yawOf(vo.linear())
                                                     : vo_yaws_.back().second + wrapAngle(yawOf(vo.linear()) - vo_yaws_.back().second));
  if (vo_yaws_.size() > kYawHistory) vo_yaws_.pop_front();
  const bool fix_ok = fix && fix->pose.matrix().allFinite() && std::isfinite(fix->stamp) &&
                      fix->stamp >= vo_yaws_.front().first && fix->stamp <= vo_.stamp + 1e-6;
  const double source = fix_ok ? yawOf(fix->pose.linear()) : 0.0;
  // the VO's turn since the fix
  const double vo_at_fix = fix_ok ? voYawAt(fix->stamp) : 0.0;
  const double vo_since_fix = vo_yaws_.back().second - vo_at_fix;
  State out = vo_;
  out.heading_aided = false;
  if (first) {
    // the origin (the VO's); the source anchored to it
    if (fix_ok) heading_offset_ = wrapAngle(yawOf(vo.linear()) - vo_since_fix - source);
    out.heading_aided = fix_ok;
  } else {
    // the VO's step since the previous pair (base_link), on the floor in 2-D mode, after the
    // pose there
    Pose3 step = vo_before.inverse() * vo;
    if (p_.two_d_mode) step = floorMotion(step);
    const Pose3 before = s_.T_odom_base;
    out.T_odom_base = before * step;
    const double disagreement =
        fix_ok && last_fix_ ? wrapAngle(source - last_fix_->second - (vo_at_fix - last_fix_->first)) : 0.0;
    // the VO's turn is a guess while it holds the last velocity or assumes standstill: the
    // source is then checked only for jumps (5 x heading_max_gap) and taken as it is
    const bool vo_turned = vo_.trusted || vo_.bridged;
    const double gap = vo_turned ? p_.heading_max_gap : 5 * p_.heading_max_gap;
    double heading = yawOf(out.T_odom_base.linear());  // the VO's turn
    if (fix_ok && last_fix_ && std::abs(disagreement) <= gap) {
      // towards the source's heading (plus the VO's turn since its fix) by heading_gain: a
      // complementary filter, the VO's turns over a few pairs, the source's beyond
      const double target = source + heading_offset_ + vo_since_fix;
      heading += (vo_turned ? p_.heading_gain : 1.0) * wrapAngle(target - heading);
      out.heading_aided = true;
    } else if (fix_ok) {
      // the source (back, or jumped) anchored again where the pose is: no jump
      heading_offset_ = wrapAngle(heading - vo_since_fix - source);
      if (last_fix_) {
        std::ostringstream os;
        os.precision(3);
        os << "the heading source's turn differed from the VO's by " << disagreement
           << " rad (heading_max_gap): not believed, anchored again";
        out.reason = out.reason.empty() ? os.str() : out.reason + "; " + os.str();
      }
    }
    out.T_odom_base.linear() = yawRotation(wrapAngle(heading - yawOf(out.T_odom_base.linear()))) * out.T_odom_base.linear();
    out.T_odom_base = orthonormal(out.T_odom_base);
  }
  last_fix_ = fix_ok ? std::optional<std::pair<double, double>>({vo_at_fix, source}) : std::nullopt;
  // the VO's covariance turned onto the pose's axes (for the heading an upper bound when aided)
  const Mat3 Rc = yawRotation(wrapAngle(yawOf(out.T_odom_base.linear()) - yawOf(vo.linear())));
  Mat6 G = Mat6::Zero();
  G.topLeftCorner<3, 3>() = Rc;
  G.bottomRightCorner<3, 3>() = Rc;
  out.pose_covariance = G * vo_.pose_covariance * G.transpose();
  if (p_.two_d_mode) {
    // z, roll and pitch are the floor's: known
    for (const int i : {2, 3, 4}) {
      out.pose_covariance.row(i).setZero();
      out.pose_covariance.col(i).setZero();
      out.pose_covariance(i, i) = kFloorVariance;
      out.twist(i) = 0.0;
      out.twist_covariance.row(i).setZero();
      out.twist_covariance.col(i).setZero();
      out.twist_covariance(i, i) = kFloorVariance;
    }
  }
  s_ = out;
}

}  // namespace vs_nav_perception
