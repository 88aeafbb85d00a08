// The TargetTracker's numeric and boolean parameters by their keys in
// config/target_tracker.yaml, named once: the nodelet reads them through this table, and a
// test holds the yaml to it (the choices given by name it parses itself). No ROS.
#pragma once

#include "vs_nav_perception/target.h"

namespace vs_nav_perception {

/// `visit(key, member)` for every parameter (double, int or bool members).
template <class Visit>
void forEachParameter(TargetParams& p, Visit&& visit) {
  visit("tracker/max_sample_points", p.tracker.max_sample_points);
  visit("tracker/pyramid_levels", p.tracker.pyramid_levels);
  visit("tracker/finest_level", p.tracker.finest_level);
  visit("tracker/max_iterations", p.tracker.max_iterations);
  visit("tracker/damping", p.tracker.damping);
  visit("tracker/huber", p.tracker.huber);
  visit("tracker/photometric", p.tracker.photometric);
  visit("tracker/max_residual", p.tracker.max_residual);
  visit("tracker/max_scale_change", p.tracker.max_scale_change);
  visit("tracker/min_area", p.tracker.min_area);
  visit("tracker/margin", p.tracker.margin);
  visit("tracker/crop_margin", p.tracker.crop_margin);
  visit("tracker/refresh_scale", p.tracker.refresh_scale);
  visit("estimation/min_baseline", p.estimator.min_baseline);
  visit("estimation/max_angle_error", p.estimator.max_angle_error);
  visit("estimation/max_vertical_tilt", p.estimator.max_vertical_tilt);
  visit("estimation/max_estimates", p.estimator.max_estimates);
  visit("size/tolerance", p.size.tolerance);
  visit("size/max_sigma", p.size.max_sigma);
  visit("size/given_sigma", p.size.given_sigma);
  visit("size/persist", p.size.persist);
  visit("size/view_margin", p.size.view_margin);
  visit("size/outlier_gate", p.size.structure.outlier_gate);
  visit("size/view_spacing", p.size.structure.view_spacing);
  visit("size/max_views", p.size.structure.max_views);
  visit("size/min_baseline", p.size.structure.min_baseline);
  visit("size/bearing_sigma_floor", p.size.structure.bearing_sigma_floor);
  visit("size/scale_sigma_floor", p.size.structure.scale_sigma_floor);
  visit("size/min_view_spread", p.size.structure.min_view_spread);
  visit("frame_buffer", p.frame_buffer);
  visit("redetect_margin", p.redetect_margin);
  visit("blind_detection_period", p.blind_detection_period);
  visit("contradiction_distance", p.contradiction_distance);
  visit("estimation/motion_drift", p.motion_drift);
  visit("estimation/heading_drift", p.heading_drift);
  visit("estimation/turn_drift", p.turn_drift);
}

}  // namespace vs_nav_perception
