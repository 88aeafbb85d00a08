#include "vs_nav_sim/unicycle.h"

#include <cmath>
#include <sstream>

namespace vs_nav_sim {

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
  return vs_nav_common::limitTwist(current, commanded, {l.max_v, l.max_w, l.max_acc_v, l.max_acc_w}, dt);
}

}  // namespace vs_nav_sim
