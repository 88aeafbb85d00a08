#include "vs_nav_perception/poster_structure.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "vs_nav_common/pose2d.h"

namespace vs_nav_perception {
namespace {

/// The rectangle's parameters: its centre (odom), the azimuth of its normal (the direction
/// from the cameras to the poster), its width and height.
using Params = Eigen::Matrix<double, 6, 1>;

std::array<Vec3, 4> rectangleCorners(const Params& q) {
  const Vec3 c = q.head<3>(), up = Vec3::UnitZ();
  const Vec3 n(std::cos(q(3)), std::sin(q(3)), 0.0);
  const Vec3 right = n.cross(up);  // the viewer's right
  const double w = q(4) / 2, h = q(5) / 2;
  return {c - w * right + h * up, c + w * right + h * up, c + w * right - h * up, c - w * right - h * up};
}

}  // namespace

std::string validate(const PosterStructureParams& p) {
  std::ostringstream os;
  if (!(p.view_spacing > 0)) os << "view_spacing must be > 0 m; ";
  if (p.max_views < 3) os << "max_views must be >= 3; ";
  if (!(p.min_baseline > 0)) os << "min_baseline must be > 0 m; ";
  if (!(p.bearing_sigma_floor > 0)) os << "bearing_sigma_floor must be > 0 rad; ";
  if (!(p.scale_sigma_floor >= 0)) os << "scale_sigma_floor must be >= 0; ";
  if (!(p.min_view_spread >= 0)) os << "min_view_spread must be >= 0 rad; ";
  if (!(p.outlier_gate > 1)) os << "outlier_gate must be > 1; ";
  return os.str();
}

PosterStructure::PosterStructure(const PosterStructureParams& p) : p_(p) {}

bool PosterStructure::addView(const std::vector<Vec2>& corners, const Pose3& T) {
  if (corners.size() != 4 || !T.matrix().allFinite()) return false;
  const Vec3 centre = T.translation();
  if (!views_.empty() && (centre - views_.back().centre).norm() < p_.view_spacing) return false;
  View v;
  v.centre = centre;
  v.T_cam_odom = T.inverse();
  for (int i = 0; i < 4; ++i) {
    if (!corners[i].allFinite()) return false;
    v.x[i] = corners[i];
    v.bearing[i] = (T.linear() * Vec3(corners[i].x(), corners[i].y(), 1.0)).normalized();
  }
  views_.push_back(v);
  while (static_cast<int>(views_.size()) > p_.max_views) views_.pop_front();
  return true;
}

bool PosterStructure::triangulate(std::array<Vec3, 4>& X, std::string& why) const {
  for (int i = 0; i < 4; ++i) {
    // min_X sum_j w_j |(I - b bᵀ)(X - c_j)|², w_j = 1 / depth_j² (the bearing error, not the
    // metric one); the weights from the previous solution
    X[i] = Vec3::Zero();
    for (int it = 0; it < 3; ++it) {
      Mat3 A = Mat3::Zero();
      Vec3 rhs = Vec3::Zero();
      for (const auto& v : views_) {
        const Vec3& b = v.bearing[i];
        const Mat3 P = Mat3::Identity() - b * b.transpose();
        double w = 1.0;
        if (it > 0) {
          const double depth = (X[i] - v.centre).dot(b);
          if (!(depth > 0.05)) {
            why = "a corner triangulates behind a view";
            return false;
          }
          w = 1.0 / (depth * depth);
        }
        A += w * P;
        rhs += w * P * v.centre;
      }
      const Eigen::LDLT<Mat3> ldlt(A);
      if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0)) {
        why = "the views do not triangulate the corners";
        return false;
      }
      X[i] = ldlt.solve(rhs);
    }
    if (!X[i].allFinite()) {
      why = "the views do not triangulate the corners";
      return false;
    }
  }
  return true;
}

bool PosterStructure::residuals(const Eigen::Matrix<double, 6, 1>& q, const std::vector<int>& used,
                                Eigen::VectorXd& r) const {
  const auto P = rectangleCorners(q);
  r.resize(8 * static_cast<Eigen::Index>(used.size()));
  Eigen::Index k = 0;
  for (const int j : used) {
    const View& v = views_[static_cast<std::size_t>(j)];
    for (int i = 0; i < 4; ++i) {
      const Vec3 c = v.T_cam_odom * P[i];
      if (!(c.z() > 0.05)) return false;
      r(k++) = c.x() / c.z() - v.x[i].x();
      r(k++) = c.y() / c.z() - v.x[i].y();
    }
  }
  return r.allFinite();
}

bool PosterStructure::fit(Eigen::Matrix<double, 6, 1>& q, const std::vector<int>& used, bool azimuth,
                          Eigen::VectorXd& r, Eigen::MatrixXd& J) const {
  using Params = Eigen::Matrix<double, 6, 1>;
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  if (!residuals(q, used, r)) return false;
  double cost = r.squaredNorm();
  J.resize(r.size(), 6);
  auto jacobian = [&]() {
    for (int k = 0; k < 6; ++k) {
      const double h = k < 3 ? 1e-4 : (k == 3 ? 1e-6 : 1e-5);
      Params qp = q;
      qp(k) += h;
      Eigen::VectorXd rp;
      if (!residuals(qp, used, rp)) return false;
      J.col(k) = (rp - r) / h;
    }
    if (!azimuth) J.col(3).setZero();  // held facing the cameras
    return true;
  };
  for (int it = 0; it < 20; ++it) {
    if (!jacobian()) return false;
    Mat6 JtJ = J.transpose() * J;
    if (!azimuth) JtJ(3, 3) = 1.0;
    const Params step = (JtJ + 1e-9 * Mat6(JtJ.diagonal().asDiagonal())).ldlt().solve(-J.transpose() * r);
    if (!step.allFinite()) break;
    Params next = q + step;
    Eigen::VectorXd rn;
    // halve a step that does not lower the cost (far from the solution, the projections
    // are far from linear)
    double shrink = 1.0;
    while (shrink > 1e-3 && (!residuals(next, used, rn) || rn.squaredNorm() > cost)) {
      shrink /= 2;
      next = q + shrink * step;
    }
    if (shrink <= 1e-3) break;
    const bool small = (next - q).cwiseAbs().maxCoeff() < 1e-7;
    q = next;
    r = rn;
    cost = r.squaredNorm();
    if (small) break;
  }
  return jacobian();
}

PosterMeasurement PosterStructure::measure() const {
  PosterMeasurement m;
  m.views = views();
  for (std::size_t a = 0; a < views_.size(); ++a)
    for (std::size_t b = a + 1; b < views_.size(); ++b)
      m.baseline = std::max(m.baseline, (views_[a].centre - views_[b].centre).norm());
  if (views_.size() < 3 || m.baseline < p_.min_baseline) {
    std::ostringstream os;
    os.precision(2);
    os << std::fixed << "the camera moved " << m.baseline << " m while tracking (" << p_.min_baseline << " needed)";
    m.why = os.str();
    return m;
  }
  Vec3 mean_centre = Vec3::Zero();
  for (const auto& v : views_) mean_centre += v.centre / double(views_.size());

  // a start: each corner triangulated on its own, the rectangle facing the cameras
  std::array<Vec3, 4> X;
  if (!triangulate(X, m.why)) return m;
  Vec3 centroid = Vec3::Zero();
  for (const auto& c : X) centroid += c / 4.0;
  const Eigen::Vector2d f = (centroid - mean_centre).head<2>().normalized();
  const Vec3 n0(f.x(), f.y(), 0.0), right0 = n0.cross(Vec3::UnitZ());
  Params q;
  q << centroid, std::atan2(f.y(), f.x()), std::abs((X[1] + X[2] - X[0] - X[3]).dot(right0)) / 2,
      std::abs((X[0] + X[1] - X[2] - X[3]).z()) / 2;
  if (!(q(4) > 0.02) || !(q(5) > 0.02)) {
    m.why = "the corners triangulate to a degenerate poster";
    return m;
  }
  double lo = 0, hi = 0;
  for (const auto& v : views_) {
    const Eigen::Vector2d d = (centroid - v.centre).head<2>();
    const double a = vs_nav_common::wrapAngle(std::atan2(d.y(), d.x()) - q(3));
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
  m.view_spread = hi - lo;
  m.azimuth_fitted = m.view_spread >= p_.min_view_spread;

  // the printed poster: a rectangle with vertical sides on a vertical plane, fitted to every
  // view's corners (Gauss-Newton on the image residuals). Its one azimuth for all four
  // corners is what the triangulation alone cannot give a poster spanning a few degrees:
  // the depths of its left and right corners, each uncertain along its ray by metres, would
  // tilt it and stretch its width. Views that do not fit (a mis-tracked frame) are left out
  // and the fit done again: least squares follows one gross view anywhere
  std::vector<int> used(views_.size());
  for (std::size_t j = 0; j < views_.size(); ++j) used[j] = static_cast<int>(j);
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  for (int round = 0;; ++round) {
    if (!fit(q, used, m.azimuth_fitted, r, J)) {
      m.why = "the fitted poster is behind a view";
      return m;
    }
    if (round == 2) break;
    std::vector<double> rms(used.size());
    for (std::size_t u = 0; u < used.size(); ++u) rms[u] = std::sqrt(r.segment(8 * u, 8).squaredNorm() / 8);
    std::vector<double> sorted = rms;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double gate = std::max(p_.outlier_gate * sorted[sorted.size() / 2], 2 * p_.bearing_sigma_floor);
    std::vector<int> kept;
    for (std::size_t u = 0; u < used.size(); ++u)
      if (rms[u] <= gate) kept.push_back(used[u]);
    if (kept.size() == used.size() || kept.size() < 3) break;
    m.outliers += static_cast<int>(used.size() - kept.size());
    used = kept;
  }
  if (!(q(4) > 0.02) || !(q(5) > 0.02)) {
    m.why = "the corners fit a degenerate poster";
    return m;
  }
  const double cost = r.squaredNorm();
  const int dof = std::max(1, static_cast<int>(r.size()) - (m.azimuth_fitted ? 6 : 5));
  const double s2 = std::max(p_.bearing_sigma_floor * p_.bearing_sigma_floor, cost / dof);
  m.rms = std::sqrt(cost / r.size());
  // the scale's relative sigma: the height's, from the fit's covariance (the camera level,
  // the sides vertical: the height does not depend on the azimuth, and it is what fixes the
  // distances PnP gives)
  Eigen::Matrix<double, 6, 6> JtJ = J.transpose() * J;
  if (!m.azimuth_fitted) JtJ(3, 3) = 1.0;
  const Eigen::Matrix<double, 6, 6> cov = s2 * JtJ.inverse();
  const double var = cov(5, 5) / (q(5) * q(5));
  m.scale_sigma = std::isfinite(var) && var >= 0 ? std::hypot(std::sqrt(var), p_.scale_sigma_floor) : 1.0;

  m.corners_odom = rectangleCorners(q);
  m.model = PosterModel::rectangle(q(4), q(5));
  m.plane_odom.n = Vec3(std::cos(q(3)), std::sin(q(3)), 0.0);
  m.plane_odom.d = m.plane_odom.n.dot(q.head<3>());
  m.valid = true;
  return m;
}

}  // namespace vs_nav_perception
