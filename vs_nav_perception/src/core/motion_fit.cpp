#include "vs_nav_perception/motion_fit.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Cholesky>

namespace vs_nav_perception {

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

}  // namespace vs_nav_perception
