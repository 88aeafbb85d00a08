#include "vs_nav_obstacles/scan.h"

#include <cmath>
#include <sstream>

namespace vs_nav_obstacles {

ScanStatus validateScan(const ScanInput& s, std::string* message) {
  std::ostringstream os;
  ScanStatus st = ScanStatus::kOk;
  const std::size_t n = s.ranges.size();
  if (n == 0) {
    os << "empty scan (no ranges)";
    st = ScanStatus::kEmpty;
  } else if (!std::isfinite(s.angle_min) || !std::isfinite(s.angle_max) || !std::isfinite(s.angle_increment) ||
             !(s.angle_increment > 0.0)) {
    os << "angle_increment must be finite and > 0 (got " << s.angle_increment << ")";
    st = ScanStatus::kBadGeometry;
  } else if ((n - 1) * s.angle_increment > 2.0 * M_PI + 1e-6) {
    os << n << " beams of " << s.angle_increment << " rad span more than a full turn";
    st = ScanStatus::kBadGeometry;
  } else if (n > 1 && std::abs(s.angle_min + (n - 1) * s.angle_increment - s.angle_max) > 1.5 * s.angle_increment) {
    os << "angle_max " << s.angle_max << " is inconsistent with angle_min " << s.angle_min << " + " << (n - 1)
       << " x angle_increment " << s.angle_increment << " = " << s.angle_min + (n - 1) * s.angle_increment;
    st = ScanStatus::kBadGeometry;
  } else if (!std::isfinite(s.range_min) || !std::isfinite(s.range_max) || s.range_min < 0.0 ||
             !(s.range_max > s.range_min)) {
    os << "need finite 0 <= range_min < range_max (got " << s.range_min << ", " << s.range_max << ")";
    st = ScanStatus::kBadRangeLimits;
  } else if (s.intensities != 0 && s.intensities != n) {
    os << "ranges and intensities differ in length (" << n << " vs " << s.intensities << ")";
    st = ScanStatus::kIntensityMismatch;
  } else {
    std::size_t valid = 0;
    for (float r : s.ranges) valid += std::isfinite(r) && r >= s.range_min && r <= s.range_max;
    if (valid == 0) {
      os << "no valid reading among " << n << " beams";
      st = ScanStatus::kNoValidReading;
    }
  }
  if (message) *message = os.str();
  return st;
}

void ScanConverter::convert(const ScanInput& s, const Pose2D& laser_in_base, std::vector<ScanPoint>& out) {
  const std::size_t n = s.ranges.size();
  if (cos_.size() != n || angle_min_ != s.angle_min || increment_ != s.angle_increment) {
    cos_.resize(n);
    sin_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double a = s.angle_min + static_cast<double>(i) * s.angle_increment;
      cos_[i] = std::cos(a);
      sin_[i] = std::sin(a);
    }
    angle_min_ = s.angle_min;
    increment_ = s.angle_increment;
  }
  const double c = std::cos(laser_in_base.theta), sn = std::sin(laser_in_base.theta);
  out.clear();
  out.reserve(n);
  bool gap = true;
  for (std::size_t i = 0; i < n; ++i) {
    const float r = s.ranges[i];
    if (!(std::isfinite(r) && r >= s.range_min && r <= s.range_max)) {
      gap = true;
      continue;
    }
    ScanPoint p;
    const double lx = r * cos_[i], ly = r * sin_[i];  // (2.1)
    p.laser = Eigen::Vector2f(float(lx), float(ly));
    p.base = Eigen::Vector2f(float(laser_in_base.x + c * lx - sn * ly), float(laser_in_base.y + sn * lx + c * ly));
    p.range = r;
    p.angle = static_cast<float>(s.angle_min + static_cast<double>(i) * s.angle_increment);
    p.beam = static_cast<int>(i);
    p.gap_before = gap;
    gap = false;
    out.push_back(p);
  }
}

}  // namespace vs_nav_obstacles
