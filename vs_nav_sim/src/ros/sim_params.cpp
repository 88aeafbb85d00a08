#include "sim_params.h"

#include <string>

namespace vs_nav_sim {

namespace {

void readIntrinsics(vs_nav_common::ParamReader& p, const std::string& ns, PinholeIntrinsics& K) {
  K.width = p.integer(ns + "/width", K.width);
  K.height = p.integer(ns + "/height", K.height);
  K.fx = p.num(ns + "/fx", K.fx);
  K.fy = p.num(ns + "/fy", K.fy);
  K.cx = p.num(ns + "/cx", (K.width - 1) / 2.0);
  K.cy = p.num(ns + "/cy", (K.height - 1) / 2.0);
}

void readMount(vs_nav_common::ParamReader& p, const std::string& ns, Mount& m) {
  m.x = p.num(ns + "/x", m.x);
  m.y = p.num(ns + "/y", m.y);
  m.z = p.num(ns + "/z", m.z);
  m.yaw = p.num(ns + "/yaw", m.yaw);
}

}  // namespace

SimConfig readConfig(vs_nav_common::ParamReader& p) {
  SimConfig c;
  p.read("physics_rate", c.physics_rate);
  p.read("odom_rate", c.odom_rate);
  p.read("cmd_timeout", c.cmd_timeout);
  c.seed = p.integer("seed", -1);
  p.read("near_clip", c.near_clip);
  p.read("far_clip", c.far_clip);
  p.read("robot/max_v", c.limits.max_v);
  p.read("robot/max_w", c.limits.max_w);
  p.read("robot/max_acc_v", c.limits.max_acc_v);
  p.read("robot/max_acc_w", c.limits.max_acc_w);
  p.read("odometry/linear_scale", c.odometry.linear_scale);
  p.read("odometry/angular_scale", c.odometry.angular_scale);
  p.read("odometry/heading_drift", c.odometry.heading_drift);
  p.read("odometry/linear_noise", c.odometry.linear_noise);
  p.read("odometry/angular_noise", c.odometry.angular_noise);
  p.read("camera/enabled", c.camera.enabled);
  p.read("camera/rate", c.camera.rate);
  p.read("camera/noise_stddev", c.camera.noise_stddev);
  c.camera.distortion = p.list("camera/distortion", 0, c.camera.distortion);
  readIntrinsics(p, "camera", c.camera.K);
  readMount(p, "camera", c.camera.mount);
  p.read("stereo/enabled", c.stereo.enabled);
  p.read("stereo/rate", c.stereo.rate);
  p.read("stereo/noise_stddev", c.stereo.noise_stddev);
  p.read("stereo/baseline", c.stereo.baseline);
  p.read("stereo/mono", c.stereo.mono);
  p.read("stereo/right_stamp_offset", c.stereo.right_stamp_offset);
  readIntrinsics(p, "stereo", c.stereo.K);
  c.stereo.mount.y = c.stereo.baseline / 2;  // default: the pair centred on the robot's axis
  readMount(p, "stereo", c.stereo.mount);
  p.read("laser/enabled", c.laser.enabled);
  p.read("laser/rate", c.laser.rate);
  auto& L = c.laser.model;
  p.read("laser/beams", L.beams);
  p.read("laser/angle_increment", L.angle_increment);
  L.angle_min = p.num("laser/angle_min", -0.5 * (L.beams - 1) * L.angle_increment);
  p.read("laser/range_min", L.range_min);
  p.read("laser/range_max", L.range_max);
  p.read("laser/range_noise", L.range_noise);
  p.read("laser/outlier_rate", L.outlier_rate);
  readMount(p, "laser", L.mount);
  p.read("laser/upside_down", c.laser.upside_down);
  return c;
}

}  // namespace vs_nav_sim
