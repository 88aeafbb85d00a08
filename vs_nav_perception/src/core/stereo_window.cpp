// The windowed refinement of a new key pair (ours): a local bundle adjustment over the
// window's points with the older key poses held, on Ceres.
#include <array>
#include <cmath>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include "vs_nav_perception/stereo_window.h"

namespace vs_nav_perception {
namespace {

/// (B.37)-(B.39): the left and right reprojection errors of Y (the left camera's frame).
template <typename T>
bool stereoResiduals(const StereoCamera& c, const T* Y, const Vec2& l, const Vec2& r, T* res) {
  if (!(Y[2] > T(1e-3))) return false;
  const T iz = T(1.0) / Y[2];
  res[0] = T(c.fx) * Y[0] * iz + T(c.cx) - T(l.x());
  res[1] = T(c.fy) * Y[1] * iz + T(c.cy) - T(l.y());
  res[2] = T(c.fx) * (Y[0] - T(c.baseline)) * iz + T(c.cx) - T(r.x());
  res[3] = T(c.fy) * Y[1] * iz + T(c.cy) - T(r.y());
  return true;
}

/// One sighting: the point X (window frame) in a left camera whose pose is
/// the angle-axis and translation of window -> camera (Y = R X + t), projected into the left
/// and right images.
struct StereoReprojection {
  StereoReprojection(const StereoCamera& c, const Vec2& l, const Vec2& r) : c(c), l(l), r(r) {}
  template <typename T>
  bool operator()(const T* pose, const T* X, T* res) const {
    T Y[3];
    ceres::AngleAxisRotatePoint(pose, X, Y);
    Y[0] += pose[3];
    Y[1] += pose[4];
    Y[2] += pose[5];
    return stereoResiduals(c, Y, l, r, res);
  }
  StereoCamera c;
  Vec2 l, r;
};

/// The same for a held key pose: only the point moves (a cheaper Jacobian).
struct StereoReprojectionHeld {
  StereoReprojectionHeld(const StereoCamera& c, const Pose3& T_window_cam, const Vec2& l, const Vec2& r)
      : c(c), T_cam_window(T_window_cam.inverse()), l(l), r(r) {}
  template <typename T>
  bool operator()(const T* X, T* res) const {
    const Eigen::Matrix<T, 3, 1> Y = T_cam_window.linear().cast<T>() * Eigen::Map<const Eigen::Matrix<T, 3, 1>>(X) +
                                     T_cam_window.translation().cast<T>();
    return stereoResiduals(c, Y.data(), l, r, res);
  }
  StereoCamera c;
  Pose3 T_cam_window;
  Vec2 l, r;
};

using PoseParams = std::array<double, 6>;

PoseParams toParams(const Pose3& T_window_cam) {
  const Pose3 T = T_window_cam.inverse();
  const Eigen::AngleAxisd aa(T.linear());
  const Vec3 w = aa.angle() * aa.axis();
  return {w.x(), w.y(), w.z(), T.translation().x(), T.translation().y(), T.translation().z()};
}

Pose3 fromParams(const double* p) {
  const Vec3 w(p[0], p[1], p[2]);
  Pose3 T = Pose3::Identity();
  const double a = w.norm();
  if (a > 1e-15) T.linear() = Eigen::AngleAxisd(a, w / a).toRotationMatrix();
  T.translation() = Vec3(p[3], p[4], p[5]);
  return T.inverse();  // the camera in the window frame
}

/// The planar prior on the motion from a held key pose to the new one, in pixel units.
struct PriorOnMotion {
  PriorOnMotion(const PlanarPrior& prior, const Pose3& T_window_key, double pixel_sigma)
      : prior(prior), T_key_window(T_window_key.inverse()), w(pixel_sigma) {}
  bool operator()(const double* pose, double* res) const {
    const Eigen::Vector4d r = w * prior.residuals(T_key_window * fromParams(pose));
    for (int i = 0; i < 4; ++i) res[i] = r(i);
    return true;
  }
  PlanarPrior prior;
  Pose3 T_key_window;
  double w;
};

double rmsOf(const StereoCamera& c, const std::vector<Pose3>& keys, const Pose3& T_new, const std::vector<Vec3>& X,
             const std::vector<WindowPoint>& points, const std::vector<int>& used) {
  double sse = 0;
  int n = 0;
  std::vector<Pose3> to_camera;  // window -> each key pair's camera
  for (const Pose3& T : keys) to_camera.push_back(T.inverse());
  const Pose3 new_from_window = T_new.inverse();
  for (std::size_t q = 0; q < used.size(); ++q) {
    const WindowPoint& p = points[static_cast<std::size_t>(used[q])];
    for (const WindowObservation& o : p.seen) {
      const Vec3 Y = (o.key < 0 ? new_from_window : to_camera[static_cast<std::size_t>(o.key)]) * X[q];
      if (!(Y.z() > 1e-3)) continue;
      sse += (projectLeft(c, Y) - o.left).squaredNorm() + (projectRight(c, Y) - o.right).squaredNorm();
      n += 4;
    }
  }
  return n > 0 ? std::sqrt(sse / n) : 0.0;
}

}  // namespace

WindowRefinement refineInWindow(const StereoCamera& c, const std::vector<Pose3>& keys, const std::vector<WindowPoint>& points,
                                const Pose3& T_window_new, double huber, double gate, int iterations,
                                const PlanarPrior* prior, int prior_key, double pixel_sigma) {
  WindowRefinement out;
  out.T_window_new = T_window_new;
  out.inlier.assign(points.size(), false);
  std::vector<int> used;
  for (std::size_t q = 0; q < points.size(); ++q) {
    bool by_new = false, valid = points[q].X.allFinite();
    for (const WindowObservation& o : points[q].seen) {
      by_new |= o.key < 0;
      valid &= o.key < static_cast<int>(keys.size()) && o.left.allFinite() && o.right.allFinite();
    }
    if (by_new && valid && points[q].seen.size() >= 2) used.push_back(static_cast<int>(q));
  }
  if (used.size() < 3) {
    out.reason = "fewer than 3 points of the window seen by the new pair";
    return out;
  }
  PoseParams pose = toParams(T_window_new);
  std::vector<Vec3> X(used.size());
  for (std::size_t q = 0; q < used.size(); ++q) X[q] = points[static_cast<std::size_t>(used[q])].X;
  out.rms_before = rmsOf(c, keys, T_window_new, X, points, used);

  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  ceres::HuberLoss loss(huber);
  problem.AddParameterBlock(pose.data(), 6);
  for (std::size_t q = 0; q < used.size(); ++q) {
    for (const WindowObservation& o : points[static_cast<std::size_t>(used[q])].seen) {
      if (o.key < 0)
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<StereoReprojection, 4, 6, 3>(
                                     new StereoReprojection(c, o.left, o.right)),
                                 &loss, pose.data(), X[q].data());
      else
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<StereoReprojectionHeld, 4, 3>(new StereoReprojectionHeld(
                                     c, keys[static_cast<std::size_t>(o.key)], o.left, o.right)),
                                 &loss, X[q].data());
      ++out.observations;
    }
  }
  if (prior && prior->active() && prior_key >= 0 && prior_key < static_cast<int>(keys.size())) {
    auto* cost = new ceres::NumericDiffCostFunction<PriorOnMotion, ceres::CENTRAL, 4, 6>(
        new PriorOnMotion(*prior, keys[static_cast<std::size_t>(prior_key)], pixel_sigma));
    problem.AddResidualBlock(cost, nullptr, pose.data());
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.points = static_cast<int>(used.size());
  if (!summary.IsSolutionUsable()) {
    out.reason = "the refinement failed: " + summary.message;
    return out;
  }
  const Pose3 T = fromParams(pose.data());
  if (!T.matrix().allFinite()) {
    out.reason = "the refinement diverged";
    return out;
  }
  out.T_window_new = T;
  out.rms_after = rmsOf(c, keys, T, X, points, used);
  const Pose3 T_new_window = T.inverse();
  for (std::size_t q = 0; q < used.size(); ++q) {
    const WindowObservation& o = points[static_cast<std::size_t>(used[q])].seen.back();
    out.inlier[static_cast<std::size_t>(used[q])] = reprojectsWithin(c, T_new_window * X[q], o.left, o.right, gate);
  }
  out.ok = true;
  return out;
}

}  // namespace vs_nav_perception
