#include "vs_nav_sim/unicycle.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace vs_nav_sim {

Pose2D integrateUnicycle(const Pose2D& p, double v, double w, double dt) {
  // (2.9) integrated exactly: the chord of the arc has length v·dt·sinc(ω dt / 2) and
  // points along θ + ω dt / 2.
  const double half = 0.5 * w * dt;
  const double sinc = std::abs(half) < 1e-6 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
  const double chord = v * dt * sinc;
  const double mid = p.theta + half;
  return {p.x + chord * std::cos(mid), p.y + chord * std::sin(mid), wrapAngle(p.theta + w * dt)};
}

std::string validate(const VelocityLimits& l) {
  std::ostringstream os;
  auto pos = [&](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v)) os << name << " must be finite and > 0 (got " << v << "); ";
  };
  pos(l.max_v, "max_v");
  pos(l.max_w, "max_w");
  pos(l.max_acc_v, "max_acc_v");
  pos(l.max_acc_w, "max_acc_w");
  return os.str();
}

Twist2D applyLimits(const Twist2D& current, const Twist2D& commanded, const VelocityLimits& l, double dt) {
  const double v_cmd = std::clamp(commanded.v, -l.max_v, l.max_v);
  const double w_cmd = std::clamp(commanded.w, -l.max_w, l.max_w);
  const double dv = std::clamp(v_cmd - current.v, -l.max_acc_v * dt, l.max_acc_v * dt);
  const double dw = std::clamp(w_cmd - current.w, -l.max_acc_w * dt, l.max_acc_w * dt);
  return {current.v + dv, current.w + dw};
}

}  // namespace vs_nav_sim
