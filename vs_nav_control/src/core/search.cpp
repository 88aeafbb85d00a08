#include "vs_nav_control/search.h"

#include <sstream>

namespace vs_nav_control {

std::string validate(const SearchParams& p) {
  std::ostringstream os;
  if (!(p.speed > 0) || !(p.step > 0) || !(p.pause >= 0) || !(p.max_angle > 0) || !(p.settle >= 0))
    os << "search_speed, search_step, search_max_angle must be > 0 and search_pause, search_settle >= 0; ";
  return os.str();
}

void Search::start(double now, double theta, double direction) {
  turned_ = step_turned_ = 0.0;
  pausing_ = true;
  phase_start_ = now;
  last_theta_ = theta;
  direction_ = direction;
}

void Search::turnedTo(double theta) {
  turned_ += std::abs(wrapAngle(theta - last_theta_));
  last_theta_ = theta;
}

Command Search::command(double now, double last_detection) {
  if (pausing_) {
    const bool looked = last_detection >= phase_start_ + p_.settle;
    if (looked || now - phase_start_ > p_.pause) {
      pausing_ = false;
      phase_start_ = now;
      step_turned_ = turned_;
    }
  } else if (turned_ - step_turned_ >= p_.step) {
    pausing_ = true;
    phase_start_ = now;
  } else {
    return Command{0.0, direction_ * p_.speed};
  }
  return Command{};
}

}  // namespace vs_nav_control
