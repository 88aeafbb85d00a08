#include "vs_nav_control/reacquisition.h"

#include <cmath>

namespace vs_nav_control {

double massCentreX(const std::vector<Vec2>& x) {
  if (x.empty()) return 0.0;
  double m10 = 0;
  for (const auto& p : x) m10 += p.x();
  return m10 / static_cast<double>(x.size());  // (3.28): m10 / m00
}

double targetBearing(const std::vector<Vec2>& x) { return x.empty() ? 0.0 : std::atan(-massCentreX(x)); }  // (3.29)

double reacquisitionOmega(const std::vector<Vec2>& x, double lambda_h) { return lambda_h * targetBearing(x); }

}  // namespace vs_nav_control
