// bench_vo OUT_DIR [--noise GREY] [--runs NAME,...] [--quality Q] [--key-ratio R] [--key-distance M]
//          [--window PX] [--circle PX] [--per-bucket N] [--planar-height M] [--planar-tilt RAD]
//          [--planar-lateral M] [--window-keys N] [--window-iterations N]   (parameters other than the defaults, for tuning; 0 = that prior term off)
//          [--two-d-mode 0|1] [--heading-gain G]   (the trajectories' two_d_mode, default 1; heading_gain)
//          [--laser-key-distance M] [--laser-key-angle RAD] [--laser-only]   (the laser odometry's key scans;
//          --laser-only: no stereo pairs, the ground truth at the scans, for tuning the laser odometry)
// Stereo visual odometry on simulated runs of 20 m and more in the shipped worlds: the
// simulator's core drives the robot round waypoints (on the ground truth), renders the
// stereo pair at 15 Hz, integrates its drifting wheel odometry; the VO runs on every pair
// on one core. Writes, per run, OUT_DIR/<run>_{gt,vo,vo_bridged,wheel}.tum (TUM: t tx ty tz
// qx qy qz qw; vo: the last velocity held over untrusted pairs, then standstill; vo_bridged:
// the wheel odometry's increments over them; vo_laser: the laser odometry's (the scans'
// heading, the wheels' distance; vs_nav_obstacles::LaserOdometry); laser: the laser odometry
// alone, at its scans; vo_heading: VO+wheel with the laser odometry's heading, the VO's
// translation steps re-chained along it, as the nodelet's ~heading_odom_topic) and OUT_DIR/<run>_timing.csv (ms per pair,
// reasons), and prints a line per run. The drift
// figures (evo's RPE per metre) come from tools/vo_bench.py, which runs this.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vs_nav_common/cli.h"
#include "vs_nav_obstacles/laser_odometry.h"
#include "vs_nav_common/pose2d.h"
#include "vs_nav_perception/stereo_pipeline.h"
#include "vs_nav_sim/camera.h"
#include "vs_nav_sim/simulation.h"
#include "vs_nav_sim/world.h"

using namespace vs_nav_perception;
namespace cli = vs_nav_common::cli;

namespace {

struct Waypoint {
  double x, y;
};

struct Run {
  std::string name, world;
  vs_nav_sim::Pose2D start;
  std::vector<Waypoint> waypoints;
};

std::vector<Run> runs() {
  std::vector<Run> r;
  // the thesis's room: twice round both boxes (34 m)
  Run room{"room_loop", "thesis_experiment.yaml", {0.0, -2.0, 0.0}, {}};
  for (int lap = 0; lap < 2; ++lap)
    for (const Waypoint w : {Waypoint{5.0, -2.0}, Waypoint{5.0, 1.6}, Waypoint{0.0, 1.6}, Waypoint{0.0, -2.0}})
      room.waypoints.push_back(w);
  r.push_back(room);
  // the corridor: to its end between the obstacles and back (21 m)
  Run corridor{"corridor_return", "corridor.yaml", {0.0, 0.0, 0.0}, {}};
  const std::vector<Waypoint> out{{3.0, -0.15}, {6.0, 0.15}, {8.5, 0.1}, {10.5, 0.0}};
  corridor.waypoints = out;
  for (auto it = out.rbegin() + 1; it != out.rend(); ++it) corridor.waypoints.push_back(*it);
  corridor.waypoints.push_back({0.0, 0.0});
  r.push_back(corridor);
  // KITTI's protocol scores segments of 100-800 m: a long run for segments of 50 and 100 m
  // (the room six times round, 101 m; only with --runs room_long)
  Run room_long{"room_long", "thesis_experiment.yaml", {0.0, -2.0, 0.0}, {}};
  for (int lap = 0; lap < 6; ++lap)
    for (const Waypoint w : {Waypoint{5.0, -2.0}, Waypoint{5.0, 1.6}, Waypoint{0.0, 1.6}, Waypoint{0.0, -2.0}})
      room_long.waypoints.push_back(w);
  r.push_back(room_long);
  // twelve times round (202 m; only with --runs room_200): segments of 100 and 150 m, the
  // shortest of KITTI's protocol
  Run room_200 = room_long;
  room_200.name = "room_200";
  room_200.waypoints.insert(room_200.waypoints.end(), room_long.waypoints.begin(), room_long.waypoints.end());
  r.push_back(room_200);
  return r;
}

void writeTum(std::ofstream& f, double t, const Pose3& T) {
  const Eigen::Quaterniond q(T.linear());
  f << std::fixed << std::setprecision(6) << t << ' ' << T.translation().x() << ' ' << T.translation().y() << ' '
    << T.translation().z() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
}

Pose3 planar(const vs_nav_sim::Pose2D& p) {
  Pose3 T = Pose3::Identity();
  T.translation() = Vec3(p.x, p.y, 0);
  T.linear() = Eigen::AngleAxisd(p.theta, Vec3::UnitZ()).toRotationMatrix();
  return T;
}

struct Sink : vs_nav_sim::SensorSink {
  vs_nav_sim::Simulation* sim = nullptr;
  /// the shipped configuration: the wheel odometry over untrusted pairs, the laser odometry's heading
  StereoOdometryPipeline* pipeline = nullptr;
  /// the same pairs' trajectories by the held velocity, the wheel odometry, the laser odometry over untrusted pairs
  StereoTrajectory *traj = nullptr, *bridged = nullptr, *bridged_laser = nullptr;
  vs_nav_obstacles::LaserOdometry* laser = nullptr;
  vs_nav_obstacles::ScanInput scan;  ///< the laser's geometry; ranges filled per scan
  std::ofstream gt, est, est_bridged, est_laser, est_aided, wheel, laser_tum, timing;
  int scans = 0, scans_matched = 0;
  bool laser_matched = false;
  double last_scan = -1e9;
  bool laser_only = false;  ///< the ground truth at the scans (no stereo pairs)
  void onScan(std::int64_t t_ns, const std::vector<float>& ranges) override {
    const auto& w = sim->odometry().pose();
    scan.ranges = ranges;
    const auto u = laser->addScan(scan, vs_nav_obstacles::Pose2D{w.x, w.y, w.theta});
    laser_matched = u.heading_from_scans;  // the nodelet publishes /laser_odom only then
    last_scan = 1e-9 * static_cast<double>(t_ns);
    ++scans;
    scans_matched += u.matched;
    writeTum(laser_tum, 1e-9 * static_cast<double>(t_ns), planar(vs_nav_sim::Pose2D{u.pose.x, u.pose.y, u.pose.theta}));
    if (laser_only) writeTum(gt, 1e-9 * static_cast<double>(t_ns), planar(sim->truePose()));
  }
  std::vector<double> ms;
  int untrusted = 0, pairs = 0, keys = 0, heading_aided = 0;
  void onStereo(std::int64_t t_ns, const cv::Mat& left, const cv::Mat& right) override {
    const double t = 1e-9 * static_cast<double>(t_ns);
    const auto& w = sim->odometry().pose();
    const auto lp = laser->poseAt(vs_nav_obstacles::Pose2D{w.x, w.y, w.theta});
    const std::optional<Pose3> laser_pose =
        lp ? std::optional<Pose3>(planar(vs_nav_sim::Pose2D{lp->x, lp->y, lp->theta})) : std::nullopt;
    pipeline->addWheelPose(t, planar(w));
    // the heading source as the nodelets have it: /laser_odom at the pair's stamp while the
    // last scan matched and is at most max_scan_age (0.5 s) old
    if (laser_pose && laser_matched && t - last_scan <= 0.5) pipeline->addHeadingPose(t, *laser_pose);
    const auto out = pipeline->process(left, right, t);
    const StereoFrame& f = out.frame;
    const auto& a = out.state;
    writeTum(est_aided, t, a.T_odom_base);
    const auto& s = traj->add(f, t);
    writeTum(est_bridged, t, bridged->add(f, t, planar(w)).T_odom_base);
    writeTum(est_laser, t, bridged_laser->add(f, t, laser_pose).T_odom_base);
    heading_aided += a.heading_aided;
    ++pairs;
    untrusted += !f.trusted;
    keys += f.new_key;
    ms.push_back(f.ms);
    timing << t << "," << f.ms << "," << f.trusted << "," << f.features << "," << f.circle_matches << "," << f.inliers << "," << f.new_key
           << "," << f.refined << "," << f.window_keys << "," << f.window_points << ",\"" << f.reason << "\"\n";
    writeTum(gt, t, planar(sim->truePose()));
    writeTum(wheel, t, planar(sim->odometry().pose()));
    writeTum(est, t, s.T_odom_base);
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::string out;
  double noise = 0.0;
  std::string only;
  StereoOdometryParams vp;
  StereoTrajectory::Params tp;
  vs_nav_obstacles::LaserOdometryParams lp;
  bool laser_only = false;
  int two_d_mode = tp.two_d_mode ? 1 : 0;
  cli::Command cmd("bench_vo", "OUT_DIR [options]",
                   "Stereo VO on the simulator's core runs (TUM files and figures into OUT_DIR; tools/vo_bench.py scores them).");
  cmd.add()("out", cli::po::value(&out)->required(), "the output folder")
      ("noise", cli::po::value(&noise)->default_value(noise), "pixel noise, grey levels")
      ("runs", cli::po::value(&only), "comma-separated run names (default: the short runs)")
      ("quality", cli::po::value(&vp.feature_quality)->default_value(vp.feature_quality), "")
      ("key-ratio", cli::po::value(&vp.key_min_inlier_ratio)->default_value(vp.key_min_inlier_ratio), "")
      ("key-distance", cli::po::value(&vp.key_max_distance)->default_value(vp.key_max_distance), "m")
      ("window", cli::po::value(&vp.klt_window)->default_value(vp.klt_window), "px")
      ("circle", cli::po::value(&vp.circle_tolerance)->default_value(vp.circle_tolerance), "px")
      ("per-bucket", cli::po::value(&vp.features_per_bucket)->default_value(vp.features_per_bucket), "")
      ("planar-height", cli::po::value(&vp.planar_height_sigma)->default_value(vp.planar_height_sigma), "m")
      ("planar-tilt", cli::po::value(&vp.planar_tilt_sigma)->default_value(vp.planar_tilt_sigma), "rad")
      ("planar-lateral", cli::po::value(&vp.planar_lateral_sigma)->default_value(vp.planar_lateral_sigma), "m")
      ("window-keys", cli::po::value(&vp.window_keys)->default_value(vp.window_keys), "")
      ("window-iterations", cli::po::value(&vp.window_iterations)->default_value(vp.window_iterations), "")
      ("two-d-mode", cli::po::value(&two_d_mode)->default_value(two_d_mode), "0 or 1")
      ("heading-gain", cli::po::value(&tp.heading_gain)->default_value(tp.heading_gain), "")
      ("laser-key-distance", cli::po::value(&lp.key_max_distance)->default_value(lp.key_max_distance), "m")
      ("laser-key-angle", cli::po::value(&lp.key_max_angle)->default_value(lp.key_max_angle), "rad")
      ("laser-only", cli::po::bool_switch(&laser_only), "the laser odometry only");
  cmd.positional("out");
  cmd.parse(argc, argv);
  tp.two_d_mode = two_d_mode != 0;
  cv::setNumThreads(1);  // the figures are for one core
  for (const Run& run : runs()) {
    const bool listed = ("," + only + ",").find("," + run.name + ",") != std::string::npos;
    if (only.empty() ? (run.name == "room_long" || run.name == "room_200") : !listed) continue;
    vs_nav_sim::World world = vs_nav_sim::loadWorld(std::string(VS_NAV_SIM_WORLDS) + "/" + run.world);
    world.robot.start = run.start;
    vs_nav_sim::SimConfig config;
    config.camera.enabled = false;
    config.laser.enabled = true;  // the laser odometry's scans
    config.stereo.noise_stddev = noise;
    config.stereo.enabled = !laser_only;
    vs_nav_sim::Simulation sim(world, config);
    StereoCamera cam;
    static_cast<vs_nav_common::PinholeIntrinsics&>(cam) = config.stereo.K;
    cam.baseline = config.stereo.baseline;
    const Pose3 T_base_cam = vs_nav_sim::opticalInWorld({0, 0, 0}, config.stereo.mount);
    StereoOdometryPipeline pipeline(StereoPipelineParams{vp, tp, true, true});
    pipeline.start(cam, T_base_cam);
    StereoTrajectory traj(T_base_cam, tp);
    StereoTrajectory bridged(T_base_cam, tp);
    // no bridge calibration: the laser odometry's turns have no scale error to learn, and its
    // increments between scans (the wheels', corrected at each scan) would bias the fit
    StereoTrajectory::Params laser_bridge = tp;
    laser_bridge.calibrate_wheel = false;
    StereoTrajectory bridged_laser(T_base_cam, laser_bridge);
    const auto& lm = config.laser.model;
    vs_nav_obstacles::LaserOdometry laser(lp,
                                          vs_nav_obstacles::Pose2D{lm.mount.x, lm.mount.y, lm.mount.yaw});
    Sink sink;
    sink.laser = &laser;
    sink.bridged_laser = &bridged_laser;
    sink.scan.angle_min = lm.angle_min;
    sink.scan.angle_increment = lm.angle_increment;
    sink.scan.angle_max = lm.angleMax();
    sink.scan.range_min = lm.range_min;
    sink.scan.range_max = lm.range_max;
    sink.sim = &sim;
    sink.laser_only = laser_only;
    sink.pipeline = &pipeline;
    sink.traj = &traj;
    sink.bridged = &bridged;
    sink.gt.open(out + "/" + run.name + "_gt.tum");
    sink.est.open(out + "/" + run.name + "_vo.tum");
    sink.est_bridged.open(out + "/" + run.name + "_vo_bridged.tum");
    sink.est_laser.open(out + "/" + run.name + "_vo_laser.tum");
    sink.laser_tum.open(out + "/" + run.name + "_laser.tum");
    sink.est_aided.open(out + "/" + run.name + "_vo_heading.tum");
    sink.wheel.open(out + "/" + run.name + "_wheel.tum");
    sink.timing.open(out + "/" + run.name + "_timing.csv");
    if (!sink.gt || !sink.est || !sink.est_bridged || !sink.est_laser || !sink.est_aided || !sink.laser_tum || !sink.wheel || !sink.timing) {
      std::fprintf(stderr, "bench_vo: cannot write the files of %s in %s (does the directory exist?)\n", run.name.c_str(),
                   out.c_str());
      return 1;
    }
    sink.timing << "t,ms,trusted,key_points,circle_matches,inliers,new_key,refined,window_keys,window_points,reason\n";
    // waypoints on the ground truth: turn in place towards the next one, then drive
    double distance = 0;
    vs_nav_sim::Pose2D last = sim.truePose();
    std::size_t k = 0;
    std::int64_t t = 0;
    while (k < run.waypoints.size() && t < static_cast<std::int64_t>(1800e9)) {  // 30 min of simulated time at most
      const auto p = sim.truePose();
      const double dx = run.waypoints[k].x - p.x, dy = run.waypoints[k].y - p.y;
      if (std::hypot(dx, dy) < 0.1) {
        ++k;
        continue;
      }
      const double e = vs_nav_common::wrapAngle(std::atan2(dy, dx) - p.theta);
      const double w = std::clamp(1.5 * e, -0.6, 0.6);
      const double v = std::abs(e) > 0.3 ? 0.0 : std::min(0.3, 0.5 * std::hypot(dx, dy) + 0.05);
      sim.command(v, w);
      t += 50'000'000;
      sim.runUntil(t, sink);
      const auto q = sim.truePose();
      distance += std::hypot(q.x - last.x, q.y - last.y);
      last = q;
      if (sim.collisions() > 0) {
        std::fprintf(stderr, "bench_vo: %s: the robot hit something at (%.2f, %.2f)\n", run.name.c_str(), q.x, q.y);
        return 1;
      }
    }
    std::vector<double> ms = sink.ms;
    std::sort(ms.begin(), ms.end());
    const auto pct = [&](double f) { return ms.empty() ? 0.0 : ms[static_cast<std::size_t>(f * (ms.size() - 1))]; };
    std::printf("%s %s %.2f m %d pairs %d keys %d untrusted ms median %.2f p95 %.2f max %.2f noise %.1f scans %d matched %d heading_aided %d\n",
                run.name.c_str(), run.world.c_str(), distance, sink.pairs, sink.keys, sink.untrusted, pct(0.5), pct(0.95),
                pct(1.0), noise, sink.scans, sink.scans_matched, sink.heading_aided);
    std::fflush(stdout);
  }
  return 0;
}
