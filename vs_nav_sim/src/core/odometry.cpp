#include "vs_nav_sim/odometry.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "vs_nav_sim/unicycle.h"

namespace vs_nav_sim {

std::string validate(const OdometryModel& m) {
  std::ostringstream os;
  if (!(m.linear_scale > 0.5 && m.linear_scale < 2.0)) os << "linear_scale must be in (0.5, 2) (got " << m.linear_scale << "); ";
  if (!(m.angular_scale > 0.5 && m.angular_scale < 2.0)) os << "angular_scale must be in (0.5, 2) (got " << m.angular_scale << "); ";
  if (!std::isfinite(m.heading_drift) || std::abs(m.heading_drift) > 1.0) os << "heading_drift must be finite, |.| <= 1 rad/m (got " << m.heading_drift << "); ";
  if (!(m.linear_noise >= 0 && m.linear_noise < 1.0)) os << "linear_noise must be in [0, 1) (got " << m.linear_noise << "); ";
  if (!(m.angular_noise >= 0 && m.angular_noise < 1.0)) os << "angular_noise must be in [0, 1) (got " << m.angular_noise << "); ";
  return os.str();
}

WheelOdometry::WheelOdometry(const OdometryModel& model, std::uint64_t seed) : model_(model), rng_(seed) {}

void WheelOdometry::reset(std::uint64_t seed) {
  rng_.seed(seed);
  normal_.reset();
  pose_ = Pose2D{};
  distance_ = 0.0;
}

void WheelOdometry::update(double ds, double dtheta) {
  // Random walk: variances proportional to the distance travelled and the angle turned,
  // so the statistics do not depend on the step size.
  const double n_s = model_.linear_noise > 0 ? model_.linear_noise * std::sqrt(std::abs(ds)) * normal_(rng_) : 0.0;
  const double n_t = model_.angular_noise > 0 ? model_.angular_noise * std::sqrt(std::abs(dtheta)) * normal_(rng_) : 0.0;
  const double ds_o = ds * model_.linear_scale + n_s;
  const double dth_o = dtheta * model_.angular_scale + model_.heading_drift * std::abs(ds) + n_t;
  // integrate the increment as an arc, as a differential drive's odometry does
  pose_ = unicycleStep(pose_, ds_o, dth_o, 1.0);
  distance_ += std::abs(ds_o);
}

OdometryCovariance odometryCovariance(const OdometryModel& m, double distance, const vs_nav_common::Twist2D& reported) {
  const double d = std::max(distance, 1e-3);
  OdometryCovariance c;
  c.xy = std::pow(m.linear_noise, 2) * d + std::pow((m.linear_scale - 1) * d, 2);
  c.yaw = std::pow(m.heading_drift * d, 2) + std::pow(m.angular_noise, 2) * d;
  c.v = std::pow(0.01 + std::abs(m.linear_scale - 1) * std::abs(reported.v), 2);
  c.w = std::pow(0.01 + std::abs(m.angular_scale - 1) * std::abs(reported.w), 2);
  return c;
}

}  // namespace vs_nav_sim
