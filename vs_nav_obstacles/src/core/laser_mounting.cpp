#include "vs_nav_obstacles/laser_mounting.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace vs_nav_obstacles {

LaserMounting laserMounting(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double max_tilt) {
  LaserMounting m;
  if (!R.allFinite() || !t.allFinite()) {
    m.error = "the laser's transform is not finite";
    return m;
  }
  // the scan plane's normal (the laser's z axis) in the base frame: ±z when level
  const double nz = R(2, 2);
  m.upside_down = nz < 0;
  m.tilt = std::atan2(std::hypot(R(0, 2), R(1, 2)), std::abs(nz));  // (acos loses precision near level)
  if (!(m.tilt <= max_tilt)) {
    std::ostringstream os;
    os.precision(3);
    os << "the laser's scan plane leans " << m.tilt * 180 / M_PI << " deg from level (at most "
       << max_tilt * 180 / M_PI << "): vs_nav needs a horizontal 2-D scan";
    m.error = os.str();
    return m;
  }
  // the beam at angle 0 (the laser's x axis) projected on the floor
  m.pose = Pose2D{t.x(), t.y(), std::atan2(R(1, 0), R(0, 0))};
  m.ok = true;
  return m;
}

ScanInput upright(const ScanInput& s, const LaserMounting& m) {
  if (!m.upside_down) return s;
  // beam k at θ_k = angle_min + k inc lies, seen from above, at −θ_k from the x axis: in
  // reverse order the angles rise again from −angle_max
  ScanInput u = s;
  u.angle_min = -s.angle_max;
  u.angle_max = -s.angle_min;
  std::reverse(u.ranges.begin(), u.ranges.end());
  return u;
}

}  // namespace vs_nav_obstacles
