// The navigator's numbers in its causes and reasons: fixed-point, `digits` decimals.
#pragma once

#include <sstream>
#include <string>

namespace vs_nav_control {

inline std::string fmt(double v, int digits = 2) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(digits);
  os << v;
  return os.str();
}

}  // namespace vs_nav_control
