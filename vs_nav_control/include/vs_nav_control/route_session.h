// A route (NavigateRoute): references driven one after another, room to room — the thesis's
// Perspective ("navigation between a sequence of landmarks ... from one room to another
// one"). It decides, after each cycle of the current waypoint's navigator, whether the route
// goes on, hands over to the next waypoint (a stop waypoint reached; a pass waypoint within
// its switch distance), ends reached, or fails naming the waypoint; and it keeps what the
// action's result reports per waypoint. The navigator's hand-over itself is
// Navigator::handOver. No ROS.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "vs_nav_control/goal_session.h"
#include "vs_nav_control/navigator.h"

namespace vs_nav_control {

enum class WaypointMode { kStop = 0, kPass = 1 };

struct RouteWaypoint {
  std::string name;                      ///< for messages ("" : its index only)
  GoalRequest request;                   ///< the reference's size, region, poster size, tolerances
  WaypointMode mode = WaypointMode::kStop;
  std::optional<Pose2D> from_previous;   ///< m, m, rad: its pose in the previous waypoint's frame (the first: the start's), as taught
  double switch_distance = 0.0;          ///< m, pass: the hand-over this close (0: RouteParams')
  /// pass: also the hand-over once the tracked poster's image is this large relative to the
  /// reference's (linear, NavigatorOutput::image_scale; 1 at the waypoint); 0: not used
  double switch_ratio = 0.0;
};

constexpr double kMaxSwitchRatio = 2.0;  ///< a pass waypoint's switch_ratio: at most twice the reference's size

struct RouteParams {
  double switch_distance = 0.6;  ///< m: a pass waypoint's hand-over distance when it gives none
};

std::string validate(const RouteParams& p);

/// What is wrong with a route: every bad waypoint's reasons, and the first one's index.
struct RouteCheck {
  std::string why;     ///< "" when every waypoint can be driven, else "waypoint K (NAME): why; ..."
  int first_bad = -1;  ///< the first bad waypoint's index (-1: none, or the route is empty)
};
/// A route is never started half-valid.
RouteCheck check(const std::vector<RouteWaypoint>& route);
inline std::string validate(const std::vector<RouteWaypoint>& route) { return check(route).why; }

/// What the action's result says of a waypoint reached.
struct WaypointRecord {
  double reached_at = 0.0;    ///< s from the route's start
  double leg_duration = 0.0;  ///< s from the previous waypoint's hand-over (the first: from the start)
  int losses = 0;             ///< its poster lost from view (tracked -> not)
  int searches = 0;           ///< SEARCH episodes
};

class RouteSession {
 public:
  /// Throws std::invalid_argument with validate's text.
  RouteSession(std::vector<RouteWaypoint> route, const RouteParams& p, double now);

  enum class Step { kContinue, kHandOver, kReached, kFailed };
  /// After the current waypoint's navigator cycle at `now` (`tracking`: its poster tracked).
  /// kHandOver: current() is now the next waypoint; kFailed: failure() says why.
  Step afterCycle(double now, const NavigatorOutput& out, bool tracking);

  std::size_t current() const { return current_; }
  std::size_t size() const { return route_.size(); }
  const RouteWaypoint& waypoint() const { return route_[current_]; }
  /// "waypoint K (NAME)" of the current one
  std::string label() const { return label(current_); }
  std::string label(std::size_t k) const;
  double switchDistance(std::size_t k) const;
  const std::vector<WaypointRecord>& records() const { return records_; }
  const std::string& failure() const { return failure_; }
  /// The last stop waypoint's estimated error when it ended (for the result)
  GoalError lastStopError() const { return last_stop_error_; }

 private:
  std::vector<RouteWaypoint> route_;
  RouteParams p_;
  double start_ = 0.0, leg_start_ = 0.0;
  std::size_t current_ = 0;
  int losses_ = 0, searches_ = 0;
  bool was_tracking_ = false;
  std::vector<WaypointRecord> records_;
  std::string failure_;
  GoalError last_stop_error_;
};

}  // namespace vs_nav_control
