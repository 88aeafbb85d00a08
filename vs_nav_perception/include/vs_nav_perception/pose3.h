// Perception's vector and pose types, and the SO(3) maps the stereo odometry's fits perturb
// rotations by.
#pragma once

#include <cmath>

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace vs_nav_perception {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Pose3 = Eigen::Isometry3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

/// [v]×
inline Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

/// exp([w]×), the rotation by |w| about w
inline Mat3 expSO3(const Vec3& w) {
  const double a = w.norm();
  if (a < 1e-12) return Mat3::Identity() + skew(w);
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

/// The pose a fraction u of the way from a to b: the translation linearly, the rotation by slerp.
inline Pose3 interpolate(const Pose3& a, const Pose3& b, double u) {
  Pose3 T = Pose3::Identity();
  T.translation() = (1 - u) * a.translation() + u * b.translation();
  T.linear() = Eigen::Quaterniond(a.linear()).slerp(u, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  return T;
}

/// the rotation vector of R
inline Vec3 logSO3(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace vs_nav_perception
