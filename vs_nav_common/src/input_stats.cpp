#include "vs_nav_common/input_stats.h"

#include <algorithm>

namespace vs_nav_common {

void InputStats::arrived(double t) {
  if (!recent_.empty() && t < recent_.back()) recent_.clear();  // the clock went back (a bag, a reset)
  recent_.push_back(t);
  ++count_;
  while (!recent_.empty() && recent_.front() < t - window_) recent_.pop_front();
}

double InputStats::rate(double now) const {
  const auto n = std::count_if(recent_.begin(), recent_.end(), [&](double t) { return t >= now - window_ && t <= now; });
  return n / window_;
}

double InputStats::age(double now) const { return recent_.empty() ? -1.0 : now - recent_.back(); }

}  // namespace vs_nav_common
