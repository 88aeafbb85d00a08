#include "vs_nav_control/route_session.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vs_nav_control {

std::string validate(const RouteParams& p) {
  if (!(p.switch_distance > 0 && p.switch_distance <= 3.0)) return "route/switch_distance must be in (0, 3] m; ";
  return "";
}

RouteCheck check(const std::vector<RouteWaypoint>& route) {
  RouteCheck c;
  if (route.empty()) {
    c.why = "the route has no waypoint";
    return c;
  }
  std::ostringstream os;
  for (std::size_t k = 0; k < route.size(); ++k) {
    const RouteWaypoint& w = route[k];
    std::ostringstream why;
    why << validate(w.request);
    if (w.mode != WaypointMode::kStop && w.mode != WaypointMode::kPass) why << "mode must be STOP (0) or PASS (1); ";
    if (w.from_previous &&
        !(std::isfinite(w.from_previous->x) && std::isfinite(w.from_previous->y) && std::isfinite(w.from_previous->theta)))
      why << "from_previous must be 3 finite numbers [x m, y m, yaw rad]; ";
    if (w.from_previous && std::hypot(w.from_previous->x, w.from_previous->y) > 100.0)
      why << "from_previous is more than 100 m away; ";
    if (!(w.switch_distance >= 0 && w.switch_distance <= 3.0)) why << "switch_distance must be in [0, 3] m; ";
    if (w.mode == WaypointMode::kStop && w.switch_distance > 0) why << "switch_distance is for pass waypoints only; ";
    if (!(w.switch_ratio >= 0 && w.switch_ratio <= kMaxSwitchRatio)) why << "switch_ratio must be in [0, 2]; ";
    if (w.mode == WaypointMode::kStop && w.switch_ratio > 0) why << "switch_ratio is for pass waypoints only; ";
    if (w.mode == WaypointMode::kPass && k + 1 == route.size()) why << "the last waypoint must be STOP (a route ends stopping); ";
    if (why.str().empty()) continue;
    os << "waypoint " << k << (w.name.empty() ? "" : " (" + w.name + ")") << ": " << why.str();
    if (c.first_bad < 0) c.first_bad = static_cast<int>(k);
  }
  c.why = os.str();
  return c;
}

RouteSession::RouteSession(std::vector<RouteWaypoint> route, const RouteParams& p, double now)
    : route_(std::move(route)), p_(p), start_(now), leg_start_(now) {
  const std::string bad = validate(route_) + validate(p_);
  if (!bad.empty()) throw std::invalid_argument(bad);
}

std::string RouteSession::label(std::size_t k) const {
  std::string s = "waypoint " + std::to_string(k);
  if (k < route_.size() && !route_[k].name.empty()) s += " (" + route_[k].name + ")";
  return s;
}

double RouteSession::switchDistance(std::size_t k) const {
  return route_[k].switch_distance > 0 ? route_[k].switch_distance : p_.switch_distance;
}

RouteSession::Step RouteSession::afterCycle(double now, const NavigatorOutput& out, bool tracking) {
  if (out.transition && out.transition->to == Behaviour::kSearch) ++searches_;
  if (was_tracking_ && !tracking) ++losses_;
  was_tracking_ = tracking;
  if (out.behaviour == Behaviour::kFailed) {
    failure_ = label() + ": " + out.failure;
    return Step::kFailed;
  }
  const RouteWaypoint& w = route_[current_];
  bool reached = out.behaviour == Behaviour::kGoalReached;
  if (!reached && w.mode == WaypointMode::kPass && out.goal_pose)
    reached = std::hypot(out.goal_pose->x, out.goal_pose->y) < switchDistance(current_);
  // by the image alone: no plane needed (a poster whose size is not known yet)
  if (!reached && w.mode == WaypointMode::kPass && w.switch_ratio > 0 && tracking)
    reached = out.image_scale >= w.switch_ratio;
  if (!reached) return Step::kContinue;
  records_.push_back(WaypointRecord{now - start_, now - leg_start_, losses_, searches_});
  if (w.mode == WaypointMode::kStop) last_stop_error_ = goalError(out.goal_pose);
  leg_start_ = now;
  losses_ = searches_ = 0;
  was_tracking_ = false;
  if (current_ + 1 == route_.size()) return Step::kReached;
  ++current_;
  return Step::kHandOver;
}

}  // namespace vs_nav_control
