// The navigator's numeric and boolean parameters by their keys in config/navigator.yaml,
// named once: the nodelet reads them through this table, and a test holds the yaml to it
// (the choices given by name — the law, the positioning scheme, the avoidance method and
// switching — the nodelet parses itself). No ROS.
#pragma once

#include "vs_nav_control/navigator.h"

namespace vs_nav_control {

/// `visit(key, member)` for every parameter (double, int or bool members).
template <class Visit>
void forEachParameter(NavigatorParams& p, Visit&& visit) {
  visit("camera/t_x", p.mount.t_x);
  visit("camera/t_y", p.mount.t_y);
  visit("camera/height", p.mount.height);
  visit("half_fov", p.half_fov);
  visit("view_margin", p.view_margin);
  visit("servo/lambda", p.servo.lambda);
  visit("servo/v_max", p.servo.v_max);
  visit("servo/profiled", p.servo.profiled);
  visit("servo/e_ref", p.servo.e_ref);
  visit("servo/z_bar", p.servo.z_bar);
  visit("servo/w_max", p.servo.w_max);
  visit("feature_tolerance", p.feature_tolerance);
  visit("reached/feature_tolerance", p.reached_feature_tolerance);
  visit("reached/wait", p.reached_wait);
  visit("reached/settle", p.reached_settle);
  visit("reached/max_refusals", p.reached_max_refusals);
  visit("positioning/distance", p.positioning_distance);
  visit("positioning/check_time", p.positioning_check_time);
  visit("positioning/force_distance", p.positioning_force_distance);
  visit("positioning/k_rho", p.positioning_params.k_rho);
  visit("positioning/v_min", p.positioning_params.v_min);
  visit("positioning/v_max", p.positioning_params.v_max);
  visit("positioning/w_max", p.positioning_params.w_max);
  visit("positioning/lookahead", p.positioning_params.lookahead);
  visit("positioning/max_heading", p.positioning_params.max_heading);
  visit("positioning/k_theta", p.positioning_params.k_theta);
  visit("positioning/backup_distance", p.positioning_params.backup_distance);
  visit("positioning/max_backup_distance", p.positioning_params.max_backup_distance);
  visit("positioning/max_backups", p.positioning_params.max_backups);
  visit("positioning/max_backup_lateral", p.positioning_params.max_backup_lateral);
  visit("positioning/lambda", p.positioning_params.lambda);
  visit("positioning/k_line", p.positioning_params.k_line);
  visit("positioning/lateral_tolerance", p.positioning_params.lateral_tolerance);
  visit("positioning/rotation_tolerance", p.positioning_params.rotation_tolerance);
  visit("positioning/position_tolerance", p.positioning_params.position_tolerance);
  visit("positioning/heading_tolerance", p.positioning_params.heading_tolerance);
  visit("positioning/spherical_distance", p.positioning_params.spherical_distance);
  visit("positioning/spherical_size", p.positioning_params.spherical_size);
  visit("avoidance/d0", p.avoidance.avoidance.d0);
  visit("avoidance/d_plus", p.avoidance.avoidance.d_plus);
  visit("avoidance/d_e", p.avoidance.avoidance.d_e);
  visit("avoidance/d_switch", p.avoidance.avoidance.d_switch);
  visit("avoidance/k", p.avoidance.avoidance.k);
  visit("avoidance/k_virtual", p.avoidance.avoidance.k_virtual);
  visit("avoidance/v", p.avoidance.avoidance.v);
  visit("avoidance/w_max", p.avoidance.avoidance.w_max);
  visit("avoidance/k1", p.avoidance.avoidance.k1);
  visit("avoidance/k2", p.avoidance.avoidance.k2);
  visit("avoidance/kv", p.avoidance.avoidance.kv);
  visit("avoidance/kw", p.avoidance.avoidance.kw);
  visit("avoidance/Dx", p.avoidance.avoidance.Dx);
  visit("avoidance/margin", p.avoidance.margin);
  visit("avoidance/horizon", p.avoidance.horizon);
  visit("avoidance/dt", p.avoidance.dt);
  visit("avoidance/reid_gate", p.avoidance.reid_gate);
  visit("avoidance/switch_margin", p.avoidance.switch_margin);
  visit("avoidance/end_clearance", p.avoidance.end_clearance);
  visit("avoidance/end_horizon", p.avoidance.end_horizon);
  visit("avoidance/side_memory", p.avoidance.side_memory);
  visit("avoidance/same_obstacle_gate", p.avoidance.same_obstacle_gate);
  visit("avoidance/model_free_horizon", p.avoidance.model_free_horizon);
  visit("avoidance/max_hull_extent", p.avoidance.max_hull_extent);
  visit("avoidance/handover_time", p.avoidance.handover_time);
  visit("avoidance/max_speed", p.avoidance.max_speed);
  visit("robot_radius", p.safety.robot_radius);
  visit("safety/v_max", p.safety.v_max);
  visit("safety/w_max", p.safety.w_max);
  visit("safety/acc_v", p.safety.acc_v);
  visit("safety/acc_w", p.safety.acc_w);
  visit("safety/stop_margin", p.safety.stop_margin);
  visit("safety/stop_time", p.safety.stop_time);
  visit("reacquisition/lambda_h", p.lambda_h);
  visit("reacquisition/thr_hc", p.thr_hc);
  visit("reacquisition/timeout", p.reacquisition_timeout);
  visit("reacquisition/max_sigma", p.reacquisition_max_sigma);
  visit("recognition_timeout", p.recognition_timeout);
  visit("estimation_grace", p.estimation_grace);
  visit("positioning_blind_time", p.positioning_blind_time);
  visit("search/speed", p.search.speed);
  visit("search/step", p.search.step);
  visit("search/pause", p.search.pause);
  visit("search/settle", p.search.settle);
  visit("search/max_angle", p.search.max_angle);
  visit("leg/speed", p.leg.speed);
  visit("leg/turn_gain", p.leg.turn_gain);
  visit("leg/w_max", p.leg.w_max);
  visit("leg/slow_distance", p.leg.slow_distance);
  visit("leg/position_tolerance", p.leg.position_tolerance);
  visit("leg/heading_tolerance", p.leg.heading_tolerance);
  visit("leg/max_time", p.leg.max_time);
  visit("passage/enabled", p.passage.enabled);
  visit("passage/min_width", p.passage.min_width);
  visit("passage/max_width", p.passage.max_width);
  visit("passage/look_ahead", p.passage.look_ahead);
  visit("passage/station", p.passage.station);
  visit("passage/lead", p.passage.lead);
  visit("passage/speed", p.passage.speed);
  visit("passage/turn_gain", p.passage.turn_gain);
  visit("passage/w_max", p.passage.w_max);
  visit("passage/beyond", p.passage.beyond);
  visit("passage/clearance", p.passage.clearance);
  visit("max_avoidance_time", p.max_avoidance_time);
  visit("max_avoidances", p.max_avoidances);
  visit("max_mission_time", p.max_mission_time);
  visit("timeouts/odometry", p.odom_timeout);
  visit("timeouts/laser", p.laser_timeout);
  visit("timeouts/camera", p.camera_timeout);
  visit("max_missing_time", p.max_missing_time);
  visit("obstacle_memory", p.obstacle_memory);
  visit("memory_cell", p.memory_cell);
  visit("recovery_turn", p.recovery_turn);
}

}  // namespace vs_nav_control
