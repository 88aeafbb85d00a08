// Messages <-> the control core's plain types.
#pragma once

#include <string>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <visualization_msgs/MarkerArray.h>

#include "vs_nav_control/navigator.h"
#include "vs_nav_control/route_session.h"
#include "vs_nav_msgs/NavigatorState.h"
#include "vs_nav_msgs/RouteWaypoint.h"
#include "vs_nav_msgs/ObstacleArray.h"
#include "vs_nav_msgs/Target.h"

namespace vs_nav_control {

OdometrySample fromMsg(const nav_msgs::Odometry& m);
/// A route's waypoint as the core checks it (a from_previous not of 3 numbers becomes a
/// non-finite one, which validate refuses naming the field).
RouteWaypoint fromMsg(const vs_nav_msgs::RouteWaypoint& m);
TargetObservation fromMsg(const vs_nav_msgs::Target& m);
/// Obstacles in the array's frame (base_link); `why` is set (and nothing returned useful)
/// when the array says the scan was bad.
ObstacleObservation fromMsg(const vs_nav_msgs::ObstacleArray& m, std::string* why);

geometry_msgs::Twist toTwist(const Command& c);
vs_nav_msgs::NavigatorState toStateMsg(const NavigatorOutput& o, const std::string& last_transition,
                                       double last_transition_time, double cycle_us);

struct MarkerStyle {
  std::string frame = "odom";
  double d0 = 0.5, d_plus = 1.0;
};
/// ξ0 and ξ+ round the followed obstacle, the predicted goal-driven motion (red when it
/// collides), the escape decision as text, the target point and the goal pose.
visualization_msgs::MarkerArray toMarkers(const NavigatorOutput& o, const ros::Time& stamp, const MarkerStyle& st);

}  // namespace vs_nav_control
