#include "vs_nav_sim/camera.h"

#include <cmath>
#include <sstream>

namespace vs_nav_sim {

Eigen::Isometry3d mountTransform(const Mount& m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(m.x, m.y, m.z);
  T.linear() = Eigen::AngleAxisd(m.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

Eigen::Isometry3d bodyToOptical() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // columns: optical x (right) = -body y, optical y (down) = -body z, optical z (fwd) = body x
  Eigen::Matrix3d R;
  R << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  T.linear() = R;
  return T;
}

Eigen::Isometry3d opticalInWorld(const Pose2D& robot, const Mount& m) {
  Eigen::Isometry3d T_map_base = Eigen::Isometry3d::Identity();
  T_map_base.translation() = Eigen::Vector3d(robot.x, robot.y, 0.0);
  T_map_base.linear() = Eigen::AngleAxisd(robot.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T_map_base * mountTransform(m) * bodyToOptical();
}

std::optional<Eigen::Vector2d> project(const PinholeIntrinsics& K, const Eigen::Isometry3d& T_world_optical,
                                       const Eigen::Vector3d& p_world) {
  const Eigen::Vector3d p = T_world_optical.inverse() * p_world;
  if (p.z() <= 1e-9) return std::nullopt;
  return Eigen::Vector2d(K.fx * p.x() / p.z() + K.cx, K.fy * p.y() / p.z() + K.cy);
}

std::string validateForRendering(const PinholeIntrinsics& K) {
  if (K.width < 16 || K.height < 16 || K.width > 8192 || K.height > 8192) {
    std::ostringstream os;
    os << "image size " << K.width << "x" << K.height << " must be within 16..8192 px";
    return os.str();
  }
  return validate(K);
}

}  // namespace vs_nav_sim
