#include "vs_nav_control/odometric_leg.h"

#include <algorithm>
#include <sstream>

namespace vs_nav_control {

std::string validate(const OdometricLegParams& p) {
  std::ostringstream os;
  if (!(p.speed > 0 && p.speed <= 2.0)) os << "leg/speed must be in (0, 2] m/s; ";
  if (!(p.turn_gain > 0)) os << "leg/turn_gain must be > 0 1/s; ";
  if (!(p.w_max > 0)) os << "leg/w_max must be > 0 rad/s; ";
  if (!(p.slow_distance >= 0)) os << "leg/slow_distance must be >= 0 m; ";
  if (!(p.position_tolerance > 0)) os << "leg/position_tolerance must be > 0 m; ";
  if (!(p.heading_tolerance > 0 && p.heading_tolerance < M_PI)) os << "leg/heading_tolerance must be in (0, pi) rad; ";
  if (!(p.max_time > 0)) os << "leg/max_time must be > 0 s; ";
  return os.str();
}

Command legCommand(const Pose2D& q, const Pose2D& end, const OdometricLegParams& p) {
  const double dx = end.x - q.x, dy = end.y - q.y;
  const double d = std::hypot(dx, dy);
  if (!(d > 1e-9)) return Command{};
  const double e = wrapAngle(std::atan2(dy, dx) - q.theta);
  const double slow = p.slow_distance > 0 ? std::min(1.0, d / p.slow_distance) : 1.0;
  return Command{p.speed * std::max(0.0, std::cos(e)) * slow, std::clamp(p.turn_gain * e, -p.w_max, p.w_max)};
}

Command legAlignCommand(const Pose2D& q, const Pose2D& end, const OdometricLegParams& p) {
  return Command{0.0, std::clamp(p.turn_gain * wrapAngle(end.theta - q.theta), -p.w_max, p.w_max)};
}

}  // namespace vs_nav_control
