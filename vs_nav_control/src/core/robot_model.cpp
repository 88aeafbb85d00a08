#include "vs_nav_control/robot_model.h"

#include <cmath>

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

namespace {

Mat3 baseToOptical() {
  Mat3 R;
  R << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  return R;
}

}  // namespace

std::optional<CameraMount> cameraMountFromPose(const Mat3& R, const Vec3& t, double max_angle, std::string* why) {
  if (!R.allFinite() || !t.allFinite()) {
    if (why) *why = "the camera's transform is not finite";
    return std::nullopt;
  }
  // the rotation between the mounting and the model's (looking ahead, level)
  const double angle = Eigen::AngleAxisd(Eigen::Quaterniond(baseToOptical().transpose() * R).normalized()).angle();
  if (!(angle <= max_angle)) {
    if (why) {
      const Vec3 z = R.col(2);
      *why = "the camera's optical axis is " + std::to_string(angle * 180 / M_PI).substr(0, 5) +
             " deg off looking straight ahead and level (its z axis in base: " + std::to_string(z.x()).substr(0, 5) +
             ", " + std::to_string(z.y()).substr(0, 5) + ", " + std::to_string(z.z()).substr(0, 5) +
             "; the image's x must point right): vs_nav's model (3.2) needs a forward, level camera";
    }
    return std::nullopt;
  }
  return CameraMount{t.x(), t.y(), t.z()};
}

Eigen::Isometry3d cameraPose(const Pose2D& r, const CameraMount& m) {
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  T_world_base.translation() = Vec3(r.x, r.y, 0);
  T_world_base.linear() = Eigen::AngleAxisd(r.theta, Vec3::UnitZ()).toRotationMatrix();
  Eigen::Isometry3d T_base_cam = Eigen::Isometry3d::Identity();
  T_base_cam.translation() = Vec3(m.t_x, m.t_y, m.height);
  T_base_cam.linear() = baseToOptical();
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
