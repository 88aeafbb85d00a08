#include "vs_nav_perception/estimation.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>

namespace vs_nav_perception {
namespace {

double rotationAngle(const Mat3& R) {
  const double c = std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

double angleBetween(const Vec3& a, const Vec3& b) {
  const double na = a.norm(), nb = b.norm();
  if (na < 1e-12 || nb < 1e-12) return 0.0;
  return std::acos(std::clamp(a.dot(b) / (na * nb), -1.0, 1.0));
}

}  // namespace

Plane transformPlane(const Plane& p, const Pose3& T_B_A) {
  Plane q;
  q.n = T_B_A.linear() * p.n;
  q.d = p.d + q.n.dot(T_B_A.translation());
  return q;
}

Mat3 planarHomography(const Pose3& T_2_1, const Plane& plane_in_1) {
  // (1.21)-(1.22): H = R + (t / d) nᵀ
  return T_2_1.linear() + T_2_1.translation() * plane_in_1.n.transpose() / plane_in_1.d;
}

std::vector<Decomposition> decompose(const Mat3& H_N) {
  cv::Mat H(3, 3, CV_64F), I = cv::Mat::eye(3, 3, CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) H.at<double>(i, j) = H_N(i, j);
  std::vector<cv::Mat> Rs, ts, ns;
  cv::decomposeHomographyMat(H, I, Rs, ts, ns);
  std::vector<Decomposition> out;
  for (std::size_t k = 0; k < Rs.size(); ++k) {
    Decomposition d;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) d.R(i, j) = Rs[k].at<double>(i, j);
      d.t_over_d(i) = ts[k].at<double>(i);
      d.n(i) = ns[k].at<double>(i);
    }
    out.push_back(d);
  }
  return out;
}

std::optional<Plane> planeFromHomography(const Mat3& H_N, const Pose3& T_2_1, double max_angle_error,
                                         double max_vertical_tilt) {
  const Vec3 t_meas = T_2_1.translation();
  const Mat3 R_meas = T_2_1.linear();
  double best = 1e9;
  std::optional<Plane> out;
  for (const auto& s : decompose(H_N)) {
    if (s.n.z() <= 0) continue;                                           // the plane faces the camera
    if (std::abs(s.n.y()) > std::sin(max_vertical_tilt)) continue;       // a vertical poster, a horizontal camera
    const double e_rot = rotationAngle(s.R.transpose() * R_meas);
    const double e_dir = angleBetween(s.t_over_d, t_meas);
    if (e_rot > max_angle_error || e_dir > max_angle_error) continue;
    if (e_rot + e_dir < best && s.t_over_d.norm() > 1e-9) {
      best = e_rot + e_dir;
      Plane p;
      p.n = s.n.normalized();
      p.d = t_meas.norm() / s.t_over_d.norm();  // (3.30)
      out = p;
    }
  }
  return out;
}

std::optional<Plane> planeFromMotion(const Mat3& H_N, const Pose3& T_2_1, bool vertical) {
  const Mat3 R = T_2_1.linear();
  const Vec3 t = T_2_1.translation();
  if (t.norm() < 1e-6) return std::nullopt;
  // unknowns: s, m_x, (m_y,) m_z;  s H_ij - t_i m_j = R_ij
  const int nm = vertical ? 2 : 3;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(9, 1 + nm);
  Eigen::VectorXd b(9);
  const int cols[3] = {0, vertical ? -1 : 1, vertical ? 1 : 2};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int r = 3 * i + j;
      A(r, 0) = H_N(i, j);
      if (cols[j] >= 0) A(r, 1 + cols[j]) = -t(i);
      b(r) = R(i, j);
    }
  const Eigen::VectorXd u = A.colPivHouseholderQr().solve(b);
  Vec3 m(u(1), vertical ? 0.0 : u(2), u(vertical ? 2 : 3));
  if (!m.allFinite() || m.norm() < 1e-9) return std::nullopt;
  Plane p;
  p.d = 1.0 / m.norm();
  p.n = m * p.d;
  if (!(p.n.z() > 0) || !(u(0) > 0)) return std::nullopt;
  return p;
}

std::optional<Plane> planeFromModel(const Quad& corners, const Intrinsics& K, const PosterModel& model) {
  if (corners.size() != 4 || !(model.area() > 0)) return std::nullopt;
  std::vector<cv::Point3d> obj;
  for (const auto& c : model.corners) obj.emplace_back(c.x(), c.y(), c.z());
  std::vector<cv::Point2d> img;
  for (const auto& c : corners) img.emplace_back(c.x(), c.y());
  cv::Mat Km = (cv::Mat_<double>(3, 3) << K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1), rvec, tvec;
  if (!cv::solvePnP(obj, img, Km, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_IPPE)) return std::nullopt;
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Plane p;
  p.n = Vec3(R.at<double>(0, 2), R.at<double>(1, 2), R.at<double>(2, 2));
  const Vec3 t(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  // the camera is level and the poster vertical (the same prior as the constrained
  // homography): the normal has no vertical component; PnP on four corners of a poster
  // that spans a few degrees tilts it by up to ~15° otherwise
  p.n.y() = 0.0;
  if (p.n.norm() < 1e-6) return std::nullopt;
  p.n.normalize();
  p.d = p.n.dot(t);
  if (p.d < 0) {
    p.n = -p.n;
    p.d = -p.d;
  }
  if (!(p.d > 0) || !p.n.allFinite()) return std::nullopt;
  return p;
}

EstimateDoubt estimateDoubt(const Vec3& P, const Pose3& T_last, const Pose3& T_now, double scale_sigma, double var_xy,
                            double var_yaw) {
  using V2 = Eigen::Vector2d;
  const V2 p = P.head<2>(), c_last = T_last.translation().head<2>(), c_now = T_now.translation().head<2>();
  const double D_last = std::max(1e-3, (p - c_last).norm()), D_now = std::max(1e-3, (p - c_now).norm());
  const V2 u = (p - c_last) / D_last, v = (p - c_now) / D_now, w(-v.y(), v.x());
  const Eigen::Matrix2d S = std::pow(scale_sigma * D_last, 2) * u * u.transpose() +
                            std::max(0.0, var_xy) * Eigen::Matrix2d::Identity() +
                            std::max(0.0, var_yaw) * D_now * D_now * w * w.transpose();
  EstimateDoubt d;
  d.position_sigma = std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(S).eigenvalues()(1)));
  d.bearing_sigma = std::min(M_PI, std::sqrt(std::max(0.0, w.dot(S * w))) / D_now);
  return d;
}

std::string validate(const EstimatorParams& p) {
  std::ostringstream os;
  if (!(p.min_baseline > 0)) os << "min_baseline must be > 0 m; ";
  if (!(p.max_angle_error > 0)) os << "max_angle_error must be > 0 rad; ";
  if (!(p.max_vertical_tilt > 0)) os << "max_vertical_tilt must be > 0 rad; ";
  if (p.max_estimates < 1) os << "max_estimates must be >= 1; ";
  return os.str();
}

TargetEstimator::TargetEstimator(const Intrinsics& K, const EstimatorParams& params) : K_(K), params_(params) {}

void TargetEstimator::reset() {
  have_last_ = have_base_ = false;
  estimates_.clear();
  n_estimates_ = 0;
}

void TargetEstimator::setLastTrackedFrame(const Mat3& G, const Pose3& T_odom_cam) {
  G_last_ = G;
  T_last_ = T_odom_cam;
  have_last_ = true;
}

void TargetEstimator::addTrackedFrame(const Mat3& G, const Pose3& T_odom_cam) {
  setLastTrackedFrame(G, T_odom_cam);
  if (!have_base_) {
    G_base_ = G;
    T_base_ = T_odom_cam;
    have_base_ = true;
    return;
  }
  const Pose3 T_2_1 = T_odom_cam.inverse() * T_base_;  // base (1) -> current (2)
  if (T_2_1.translation().norm() < params_.min_baseline) return;
  const Mat3 H_N = K_.Kinv() * G * G_base_.inverse() * K_.K();  // base -> current, normalized
  const auto plane = params_.plane_from == PlaneFrom::kMotion
                         ? planeFromMotion(H_N, T_2_1, true)
                         : planeFromHomography(H_N / H_N(1, 1), T_2_1, params_.max_angle_error, params_.max_vertical_tilt);
  if (plane) {
    estimates_.push_back(transformPlane(*plane, T_base_));  // in odom
    if (static_cast<int>(estimates_.size()) > params_.max_estimates) estimates_.erase(estimates_.begin());
    n_estimates_ = static_cast<int>(estimates_.size());
  }
  G_base_ = G;
  T_base_ = T_odom_cam;
}

bool TargetEstimator::setPlaneFromModel(const Quad& corners, const Pose3& T_odom_cam, const PosterModel& model) {
  const auto p = planeFromModel(corners, K_, model);
  if (!p) return false;
  estimates_.assign(1, transformPlane(*p, T_odom_cam));
  n_estimates_ = 1;
  return true;
}

Plane TargetEstimator::planeInOdom() const {
  Plane m;
  if (estimates_.empty()) return m;
  Vec3 n = Vec3::Zero();
  double d = 0;
  for (const auto& e : estimates_) {
    n += e.n;
    d += e.d;
  }
  m.n = n.normalized();
  m.d = d / double(estimates_.size());
  return m;
}

Plane TargetEstimator::planeInCamera(const Pose3& T_odom_cam) const {
  return transformPlane(planeInOdom(), T_odom_cam.inverse());
}

TargetEstimator::Prediction TargetEstimator::predict(const Pose3& T_odom_cam, const Quad& region) const {
  Prediction p;
  if (!have_last_ || !planeKnown()) return p;
  p.valid = true;
  const Plane plane_last = planeInCamera(T_last_);
  const Pose3 T_now_last = T_odom_cam.inverse() * T_last_;
  const Mat3 H = planarHomography(T_now_last, plane_last);  // (3.31), normalized: last -> now
  const Mat3 toLast = K_.Kinv() * G_last_;                   // reference pixels -> last normalized
  p.H_N = H * toLast * K_.K();
  p.G = K_.K() * H * toLast;
  for (const auto& m : region) {
    const Vec3 x_last = toLast * Vec3(m.x(), m.y(), 1.0);
    const Vec3 x_now = H * x_last;
    // x_last is the point's direction at the last frame up to a scale whose sign is that
    // of its third coordinate (the point was in front there); the depth now has the sign
    // of x_now.z relative to it
    const double depth = x_now.z() * (x_last.z() >= 0 ? 1.0 : -1.0);
    p.depths.push_back(depth);
    if (!(depth > 1e-9)) p.behind = true;
    p.corners.push_back(K_.denormalize(Vec2(x_now.x() / x_now.z(), x_now.y() / x_now.z())));
  }
  const double s = p.G(2, 2);
  if (std::abs(s) > 1e-12) p.G /= s;
  return p;
}

}  // namespace vs_nav_perception
