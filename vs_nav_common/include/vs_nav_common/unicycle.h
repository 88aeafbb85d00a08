// The differential-drive base's kinematics: the unicycle (2.9) integrated exactly, and the
// limiter that saturates a velocity command and bounds its change by the accelerations.
// Header-only, no ROS.
#pragma once

#include <algorithm>
#include <cmath>

#include "vs_nav_common/pose2d.h"

namespace vs_nav_common {

/// (2.9) x' = v cos θ, y' = v sin θ, θ' = ω over `dt` s with constant (v, ω), in closed
/// form: the arc's chord v dt sinc(ω dt / 2) along θ + ω dt / 2 (stable as ω -> 0).
inline Pose2D unicycleStep(const Pose2D& p, double v, double w, double dt) {
  const double half = 0.5 * w * dt;
  const double sinc = std::abs(half) < 1e-6 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
  const double chord = v * dt * sinc;
  const double mid = p.theta + half;
  return {p.x + chord * std::cos(mid), p.y + chord * std::sin(mid), wrapAngle(p.theta + w * dt)};
}

/// A base's velocity: v m/s forwards, w rad/s counter-clockwise.
struct Twist2D {
  double v = 0.0;
  double w = 0.0;
};

/// What a base can do: |v| ≤ max_v m/s, |w| ≤ max_w rad/s, |dv/dt| ≤ max_acc_v m/s²,
/// |dw/dt| ≤ max_acc_w rad/s².
struct TwistLimits {
  double max_v = 0.0, max_w = 0.0;
  double max_acc_v = 0.0, max_acc_w = 0.0;
};

/// `commanded` saturated, then reached from `current` no faster than the accelerations allow
/// over `dt` s.
inline Twist2D limitTwist(const Twist2D& current, const Twist2D& commanded, const TwistLimits& l, double dt) {
  const double v_cmd = std::clamp(commanded.v, -l.max_v, l.max_v);
  const double w_cmd = std::clamp(commanded.w, -l.max_w, l.max_w);
  const double dv = std::clamp(v_cmd - current.v, -l.max_acc_v * dt, l.max_acc_v * dt);
  const double dw = std::clamp(w_cmd - current.w, -l.max_acc_w * dt, l.max_acc_w * dt);
  return {current.v + dv, current.w + dw};
}

}  // namespace vs_nav_common
