#include "vs_nav_control/visual_prediction.h"

#include <cmath>

namespace vs_nav_control {

VisualPrediction::VisualPrediction(const CameraMount& mount, double z_bar)
    : T_base_cam_(cameraPose(Pose2D{}, mount)), z_bar_(z_bar) {}

VisualState VisualPrediction::predict(const std::vector<Vec2>& x, const Mat3& H_N, const std::optional<Plane>& plane,
                                      const Pose2D& delta) const {
  VisualState s;
  const std::size_t n = x.size();
  std::vector<double> Z = plane ? depthsOnPlane(x, *plane) : std::vector<double>(n, z_bar_);
  for (double& z : Z)
    if (!std::isfinite(z) || z <= 0.05) z = z_bar_;
  if (delta.x == 0.0 && delta.y == 0.0 && delta.theta == 0.0) {
    s.x = x;
    if (plane) s.Z = Z;
    s.H_N = H_N;
    s.plane = plane;
    return s;
  }
  // the camera moved with the robot by `delta`: the corners' points seen from there
  Eigen::Isometry3d T_d = Eigen::Isometry3d::Identity();
  T_d.translation() = Vec3(delta.x, delta.y, 0);
  T_d.linear() = Eigen::AngleAxisd(delta.theta, Vec3::UnitZ()).toRotationMatrix();
  const Eigen::Isometry3d T_pred_now = (T_base_cam_.inverse() * T_d * T_base_cam_).inverse();
  const Mat3 R = T_pred_now.linear();
  const Vec3 tr = T_pred_now.translation();
  double Zmean = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 P = T_pred_now * (Z[i] * Vec3(x[i].x(), x[i].y(), 1.0));
    if (P.z() < 0.05) return VisualState{};  // behind the predicted camera: no features
    s.x.emplace_back(P.x() / P.z(), P.y() / P.z());
    s.Z.push_back(P.z());
    Zmean += Z[i] / double(n);
  }
  if (!plane) s.Z.clear();
  // without a plane, the fronto-parallel one at the mean depth
  const Plane pl = plane ? *plane : Plane{Vec3::UnitZ(), Zmean};
  const Mat3 H_rel = R + tr * pl.n.transpose() / pl.d;  // (3.31): X' = R X + t on nᵀX = d
  s.H_N = H_rel * H_N;
  Plane np;
  np.n = R * pl.n;
  np.d = pl.d + np.n.dot(tr);
  if (plane) s.plane = np;
  return s;
}

}  // namespace vs_nav_control
