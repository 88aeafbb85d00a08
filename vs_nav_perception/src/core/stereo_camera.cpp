#include "vs_nav_perception/stereo_camera.h"

#include <cmath>
#include <sstream>

namespace vs_nav_perception {

std::string validate(const StereoCamera& c) {
  std::ostringstream os;
  const std::string K = validate(static_cast<const vs_nav_common::PinholeIntrinsics&>(c));
  if (!K.empty()) os << K << "; ";
  if (!(c.baseline > 0) || !std::isfinite(c.baseline))
    os << "baseline must be > 0 m (right camera_info P[3] = -fx * baseline); ";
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

}  // namespace vs_nav_perception
