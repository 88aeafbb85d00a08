#include "conversions.h"

#include <cmath>

#include <tf2/utils.h>

#include "vs_nav_obstacles/pose2d.h"

namespace vs_nav_control {

RouteWaypoint fromMsg(const vs_nav_msgs::RouteWaypoint& m) {
  RouteWaypoint w;
  w.name = m.name;
  w.request.image_width = static_cast<int>(m.reference.width);
  w.request.image_height = static_cast<int>(m.reference.height);
  w.request.region = m.region;
  w.request.poster_size = m.poster_size;
  w.request.position_tolerance = m.position_tolerance;
  w.request.heading_tolerance = m.heading_tolerance;
  w.mode = static_cast<WaypointMode>(m.mode);
  if (m.from_previous.size() == 3) w.from_previous = Pose2D{m.from_previous[0], m.from_previous[1], m.from_previous[2]};
  else if (!m.from_previous.empty()) w.from_previous = Pose2D{NAN, NAN, NAN};
  w.switch_distance = m.switch_distance;
  w.switch_ratio = m.switch_ratio;
  return w;
}

OdometrySample fromMsg(const nav_msgs::Odometry& m) {
  OdometrySample s;
  s.stamp = m.header.stamp.toSec();
  s.pose = Pose2D{m.pose.pose.position.x, m.pose.pose.position.y, tf2::getYaw(m.pose.pose.orientation)};
  s.v = m.twist.twist.linear.x;
  s.w = m.twist.twist.angular.z;
  return s;
}

TargetObservation fromMsg(const vs_nav_msgs::Target& m) {
  TargetObservation t;
  t.stamp = m.header.stamp.toSec();
  switch (m.status) {
    case vs_nav_msgs::Target::TRACKING: t.status = TargetState::kTracking; break;
    case vs_nav_msgs::Target::ESTIMATED: t.status = TargetState::kEstimated; break;
    case vs_nav_msgs::Target::BEHIND_CAMERA: t.status = TargetState::kBehindCamera; break;
    default: t.status = TargetState::kLost; break;
  }
  if (t.status == TargetState::kTracking || t.status == TargetState::kEstimated)
    for (int i = 0; i < 4; ++i) t.corners.emplace_back(m.corners_normalized[2 * i], m.corners_normalized[2 * i + 1]);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) t.H_N(r, c) = m.H_N[3 * r + c];
  if (m.plane_known) t.plane = Plane{Vec3(m.plane_normal.x, m.plane_normal.y, m.plane_normal.z), m.plane_distance};
  t.bearing_sigma = std::isfinite(m.bearing_sigma) ? m.bearing_sigma : -1.0;
  t.last_detection = m.last_detection.isZero() ? -1.0 : m.last_detection.toSec();
  return t;
}

ObstacleObservation fromMsg(const vs_nav_msgs::ObstacleArray& m, std::string* why) {
  ObstacleObservation o;
  o.stamp = m.header.stamp.toSec();
  o.sensor_origin = Vec2(m.sensor_origin.x, m.sensor_origin.y);
  if (!m.status.empty() && m.status != "ok") {
    if (why) *why = "obstacles: " + m.status;
    return o;
  }
  for (const auto& ob : m.obstacles) {
    ObstacleModel model;
    for (const auto& p : ob.points) model.points.emplace_back(p.x, p.y);
    vs_nav_obstacles::Points knots;
    // the spline's own knots (older recordings without them: the convex chain)
    for (const auto& p : (ob.knots.empty() ? ob.convex_chain : ob.knots)) knots.emplace_back(p.x, p.y);
    if (knots.empty()) knots = model.points;
    model.spline = vs_nav_obstacles::BSpline::interpolate(knots);
    o.obstacles.push_back(std::move(model));
  }
  return o;
}

geometry_msgs::Twist toTwist(const Command& c) {
  geometry_msgs::Twist t;
  t.linear.x = c.v;
  t.angular.z = c.w;
  return t;
}

vs_nav_msgs::NavigatorState toStateMsg(const NavigatorOutput& o, const std::string& last_transition,
                                       double last_transition_time, double cycle_us) {
  vs_nav_msgs::NavigatorState s;
  s.header.stamp = ros::Time(std::max(0.0, o.stamp));
  s.header.frame_id = "odom";
  s.behaviour = toString(o.behaviour);
  s.last_transition = last_transition;
  s.last_transition_time = last_transition_time;
  s.controller = o.controller;
  s.missing = o.missing;
  s.rejected = o.rejected;
  s.failure = o.failure;
  s.emergency_stop = o.emergency_stop;
  s.cmd = toTwist(o.command);
  s.v_go = o.go.v;
  s.w_go = o.go.w;
  s.v_co = o.co.v;
  s.w_co = o.co.w;
  s.lambda = o.lambda;
  s.avoidance_active = o.avoidance_active;
  s.escape = o.escape;
  s.virtual_used = o.virtual_used;
  s.avoidance_obstacle = o.avoidance_obstacle;
  s.avoidance_episodes = o.avoidance_episodes;
  s.end_blocked = o.end_blocked;
  s.model_free = o.model_free;
  s.w_virtual = o.w_virtual;
  s.clockwise = o.clockwise;
  s.delta_obs = o.errors.delta_obs;
  s.delta = o.errors.delta;
  s.alpha = o.errors.alpha;
  s.chi = o.errors.chi;
  s.feature_error = o.feature_error;
  s.request_detection = o.request_detection;
  s.goal_check = o.goal_check;
  s.goal_pose_known = o.goal_pose.has_value();
  if (o.goal_pose) {
    s.goal_pose.x = o.goal_pose->x;
    s.goal_pose.y = o.goal_pose->y;
    s.goal_pose.theta = o.goal_pose->theta;
  }
  s.positioning_step = o.positioning_step;
  s.collision_predicted = o.collision_predicted;
  s.collision_time = o.collision_time;
  s.robot.x = o.robot.x;
  s.robot.y = o.robot.y;
  s.robot.theta = o.robot.theta;
  s.cycle_us = cycle_us;
  return s;
}

namespace {

using visualization_msgs::Marker;

Marker marker(const ros::Time& stamp, const std::string& frame, const std::string& ns, int type, double r, double g,
              double b, double scale) {
  Marker m;
  m.header.stamp = stamp;
  m.header.frame_id = frame;
  m.ns = ns;
  m.id = 0;
  m.type = type;
  m.action = Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = scale;
  m.color.r = r;
  m.color.g = g;
  m.color.b = b;
  m.color.a = 1.0;
  m.lifetime = ros::Duration(0.5);
  return m;
}

geometry_msgs::Point pt(double x, double y, double z = 0.02) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

}  // namespace

visualization_msgs::MarkerArray toMarkers(const NavigatorOutput& o, const ros::Time& stamp, const MarkerStyle& st) {
  visualization_msgs::MarkerArray a;
  if (o.followed && !o.followed->spline.empty()) {
    // the envelopes on the robot's side of the curve
    const auto pr = o.followed->spline.project(Vec2(o.robot.x, o.robot.y));
    const double s = pr.side >= 0 ? 1.0 : -1.0;
    auto xi0 = marker(stamp, st.frame, "xi0", Marker::LINE_STRIP, 0.0, 0.8, 0.2, 0.02);
    for (const auto& q : vs_nav_obstacles::envelope(o.followed->spline, st.d0, s, 10)) xi0.points.push_back(pt(q.x(), q.y()));
    a.markers.push_back(xi0);
    auto xip = marker(stamp, st.frame, "xi_plus", Marker::LINE_STRIP, 0.9, 0.8, 0.0, 0.015);
    for (const auto& q : vs_nav_obstacles::envelope(o.followed->spline, st.d_plus, s, 10))
      xip.points.push_back(pt(q.x(), q.y()));
    a.markers.push_back(xip);
  } else {
    for (const char* ns : {"xi0", "xi_plus"}) {
      Marker m = marker(stamp, st.frame, ns, Marker::LINE_STRIP, 0, 0, 0, 0.01);
      m.action = Marker::DELETE;
      a.markers.push_back(m);
    }
  }
  auto pred = marker(stamp, st.frame, "predicted", Marker::LINE_STRIP, o.collision_predicted ? 1.0 : 0.2,
                     o.collision_predicted ? 0.1 : 0.5, o.collision_predicted ? 0.1 : 1.0, 0.02);
  for (const auto& q : o.predicted) pred.points.push_back(pt(q.x, q.y));
  if (pred.points.size() < 2) pred.action = Marker::DELETE;
  a.markers.push_back(pred);
  // dark: the configured backgrounds are light (white text did not read)
  auto text = marker(stamp, st.frame, "decision", Marker::TEXT_VIEW_FACING, 0.05, 0.1, 0.4, 0.15);
  text.pose.position = pt(o.robot.x, o.robot.y, 0.8);
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s | %s | lambda %.2f%s%s", toString(o.behaviour), o.controller.c_str(), o.lambda,
                o.escape ? (o.virtual_used ? " | escape (virtual line)" : " | escape") : "",
                o.emergency_stop ? " | E-STOP" : "");
  text.text = buf;
  a.markers.push_back(text);
  if (o.target_point) {
    auto tp = marker(stamp, st.frame, "target", Marker::SPHERE, 1.0, 0.4, 0.0, 0.15);
    tp.pose.position = pt(o.target_point->x(), o.target_point->y(), 0.9);
    a.markers.push_back(tp);
  }
  if (o.goal_pose) {
    // the goal in odom: robot ⊕ goal_pose⁻¹
    const Pose2D g = vs_nav_obstacles::compose(o.robot, vs_nav_obstacles::inverse(*o.goal_pose));
    const double gx = g.x, gy = g.y, gth = g.theta;
    auto arrow = marker(stamp, st.frame, "goal", Marker::ARROW, 0.1, 0.9, 0.1, 0.05);
    arrow.scale.x = 0.4;
    arrow.scale.y = arrow.scale.z = 0.06;
    arrow.pose.position = pt(gx, gy);
    arrow.pose.orientation.z = std::sin(gth / 2);
    arrow.pose.orientation.w = std::cos(gth / 2);
    a.markers.push_back(arrow);
  }
  return a;
}

}  // namespace vs_nav_control
