#include "vs_nav_perception/wheel_calibration.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vs_nav_perception {

namespace {

/// base_link's planar motion as an arc: signed distance along it, heading change
std::pair<double, double> arcOf(const Pose3& M) {
  const double yaw = std::atan2(M(1, 0), M(0, 0));
  const Vec3 t = M.translation();
  const double d = std::hypot(t.x(), t.y());
  // forwards when the chord points ahead of the mid-heading
  const double along = std::cos(yaw / 2) * t.x() + std::sin(yaw / 2) * t.y();
  return {along < 0 ? -d : d, yaw};
}

}  // namespace

std::string validate(const WheelCalibrationParams& p) {
  std::ostringstream os;
  if (!(p.memory > 0) || !std::isfinite(p.memory)) os << "bridge_calibration/memory must be > 0 s; ";
  if (!(p.min_turn >= 0) || !(p.min_distance >= 0)) os << "bridge_calibration/min_turn and min_distance must be >= 0; ";
  if (!(p.max_correction >= 0 && p.max_correction < 0.5)) os << "bridge_calibration/max_correction must be in [0, 0.5); ";
  return os.str();
}

WheelCalibration::WheelCalibration(const Params& p) : p_(p) {
  const std::string err = validate(p_);
  if (!err.empty()) throw std::invalid_argument("wheel calibration: " + err);
}

void WheelCalibration::add(const Pose3& wheel, const Pose3& vo, double dt) {
  if (!(dt > 0) || !wheel.matrix().allFinite() || !vo.matrix().allFinite()) return;
  const auto [ds_w, th_w] = arcOf(wheel);
  const auto [ds_v, th_v] = arcOf(vo);
  const double keep = std::exp(-dt / p_.memory);
  dd_ = keep * dd_ + ds_w * ds_w;
  dv_ = keep * dv_ + ds_w * ds_v;
  const Eigen::Vector2d x(th_w, std::abs(ds_w));
  A_ = keep * A_ + x * x.transpose();
  b_ = keep * b_ + x * th_v;
  turned_ = keep * turned_ + std::abs(th_w);
  driven_ = keep * driven_ + std::abs(ds_w);
}

double WheelCalibration::distanceScale() const {
  if (driven_ < p_.min_distance || !(dd_ > 0)) return 1.0;
  return std::clamp(dv_ / dd_, 1.0 - p_.max_correction, 1.0 + p_.max_correction);
}

Eigen::Vector2d WheelCalibration::turnModel() const {
  const bool turns = turned_ >= p_.min_turn, drives = driven_ >= p_.min_distance;
  Eigen::Vector2d c(1.0, 0.0);
  if (turns && drives) {
    c = A_.ldlt().solve(b_);
    if (!c.allFinite()) c = Eigen::Vector2d(1.0, 0.0);
  } else if (turns && A_(0, 0) > 0) {
    c(0) = b_(0) / A_(0, 0);  // turns only: the scale alone
  } else if (drives && A_(1, 1) > 0) {
    c(1) = (b_(1) - A_(0, 1)) / A_(1, 1);  // straight driving only: the drift alone (turns as they are)
  }
  c(0) = std::clamp(c(0), 1.0 - p_.max_correction, 1.0 + p_.max_correction);
  c(1) = std::clamp(c(1), -p_.max_correction, p_.max_correction);
  return c;
}

double WheelCalibration::turnScale() const { return turnModel()(0); }

double WheelCalibration::headingDrift() const { return turnModel()(1); }

Pose3 arcMotion(double distance, double yaw) {
  Pose3 M = Pose3::Identity();
  M.translation() = Vec3(distance * std::cos(yaw / 2), distance * std::sin(yaw / 2), 0.0);
  M.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  return M;
}

Pose3 WheelCalibration::correct(const Pose3& wheel) const {
  const auto [ds, th] = arcOf(wheel);
  const Eigen::Vector2d c = turnModel();
  return arcMotion(distanceScale() * ds, c(0) * th + c(1) * std::abs(ds));
}

std::string WheelCalibration::describe() const {
  std::ostringstream os;
  os.precision(4);
  os << "distance scale " << distanceScale() << ", turn scale " << turnScale() << ", heading drift " << headingDrift()
     << " rad/m";
  return os.str();
}

}  // namespace vs_nav_perception
