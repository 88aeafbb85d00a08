#include "vs_nav_control/robot_model.h"

namespace vs_nav_control {

Eigen::Matrix<double, 6, 2> robotJacobian(const CameraMount& m) {
  Eigen::Matrix<double, 6, 2> J;
  // v drives the camera straight along its optical axis; w turns it about its (down) y
  // axis and swings its centre, which sits t_x ahead and t_y left of the wheel axis
  J << 0, -m.t_x,  //
      0, 0,        //
      1, -m.t_y,   //
      0, 0,        //
      0, -1,       //
      0, 0;
  return J;
}

Eigen::Isometry3d cameraPose(const Pose2D& r, const CameraMount& m) {
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  T_world_base.translation() = Vec3(r.x, r.y, 0);
  T_world_base.linear() = Eigen::AngleAxisd(r.theta, Vec3::UnitZ()).toRotationMatrix();
  Eigen::Isometry3d T_base_cam = Eigen::Isometry3d::Identity();
  T_base_cam.translation() = Vec3(m.t_x, m.t_y, m.height);
  Mat3 R;
  R << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  T_base_cam.linear() = R;
  return T_world_base * T_base_cam;
}

bool projectPoint(const Pose2D& robot, const CameraMount& m, const Vec3& p, Vec2& x, double* depth) {
  const Vec3 c = cameraPose(robot, m).inverse() * p;
  if (depth) *depth = c.z();
  if (c.z() <= 1e-6) return false;
  x = Vec2(c.x() / c.z(), c.y() / c.z());
  return true;
}

}  // namespace vs_nav_control
