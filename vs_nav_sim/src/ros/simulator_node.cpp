// ROS node around vs_nav_sim::Simulation: reads parameters, publishes the sensors, /clock,
// odometry, tf and ground truth, takes /cmd_vel, offers reset / set_pose / render_camera.
// All maths lives in the core library; this file only converts and schedules.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <sstream>

#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/callback_queue.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Empty.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>
#include <vs_nav_msgs/CollisionEvent.h>
#include <vs_nav_msgs/InjectFault.h>
#include <vs_nav_msgs/RenderCamera.h>
#include <vs_nav_msgs/SetRobotPose.h>
#include <vs_nav_msgs/SetSensorEnabled.h>
#include <vs_nav_msgs/SimulatorStats.h>

#include "sim_conversions.h"
#include "sim_params.h"
#include "vs_nav_common/ros/param_reader.h"
#include "world_markers.h"
#include "vs_nav_sim/delay_line.h"
#include "vs_nav_sim/faults.h"
#include "vs_nav_sim/pacing.h"
#include "vs_nav_sim/scenario.h"
#include "vs_nav_sim/simulation.h"

namespace {

using namespace vs_nav_sim;

using Params = vs_nav_common::ParamReader;



class SimulatorNode : public SensorSink {
 public:
  SimulatorNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, Simulation& sim, double rate_factor, bool map_tf,
                bool ground_truth)
      : nh_(nh), sim_(sim), map_tf_(map_tf), ground_truth_(ground_truth), pacer_(rate_factor) {
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    const auto& c = sim.config();
    if (c.camera.enabled) {
      // through image_transport, as a camera driver: camera/image_raw/compressed too when a
      // compressed plugin is installed (vs_nav_perception has one)
      image_transport_ = std::make_unique<image_transport::ImageTransport>(nh);
      cam_pub_ = image_transport_->advertise("camera/image_raw", 2);
      cam_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>("camera/camera_info", 2);
    }
    if (c.stereo.enabled) {
      left_pub_ = nh.advertise<sensor_msgs::Image>("stereo/left/image_raw", 2);
      right_pub_ = nh.advertise<sensor_msgs::Image>("stereo/right/image_raw", 2);
      left_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>("stereo/left/camera_info", 2);
      right_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>("stereo/right/camera_info", 2);
    }
    if (c.laser.enabled) scan_pub_ = nh.advertise<sensor_msgs::LaserScan>("scan", 5);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 20);
    tf_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
    if (ground_truth_) {
      gt_pub_ = nh.advertise<nav_msgs::Odometry>("ground_truth/odom", 20);
      path_pub_ = nh.advertise<nav_msgs::Path>("ground_truth/path", 1, true);
    }
    collision_pub_ = nh.advertise<vs_nav_msgs::CollisionEvent>("simulator/collision", 10);
    stats_pub_ = nh.advertise<vs_nav_msgs::SimulatorStats>("simulator/stats", 1);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("simulator/markers", 1, true);
    cmd_sub_ = nh.subscribe("cmd_vel", 10, &SimulatorNode::onCmd, this, ros::TransportHints().tcpNoDelay());
    reset_srv_ = pnh.advertiseService("reset", &SimulatorNode::onReset, this);
    pose_srv_ = pnh.advertiseService("set_pose", &SimulatorNode::onSetPose, this);
    render_srv_ = pnh.advertiseService("render_camera", &SimulatorNode::onRender, this);
    sensor_srv_ = pnh.advertiseService("set_sensor_enabled", &SimulatorNode::onSetSensor, this);
    fault_srv_ = pnh.advertiseService("inject_fault", &SimulatorNode::onInjectFault, this);
    publishStatic();
    publishWorldMarkers();
  }

  void spin() {
    auto* queue = ros::getGlobalCallbackQueue();
    resetPacing();
    auto last_stats = std::chrono::steady_clock::now();
    SimTiming t0 = sim_.timing();
    double sim0 = stamp(sim_.now()).toSec();
    while (ros::ok()) {
      const std::int64_t next = sim_.nextEventTime();
      if (pacer_.paced()) {
        const auto due = pacer_.due(next);
        for (;;) {
          const auto now = std::chrono::steady_clock::now();
          if (now >= due) break;
          queue->callAvailable(ros::WallDuration(std::chrono::duration<double>(due - now).count()));
          if (!ros::ok()) return;
        }
      }
      queue->callAvailable(ros::WallDuration(0));
      if (reset_requested_) {
        reset_requested_ = false;
        continue;
      }
      publishClock(sim_.nextEventTime());
      sim_.processNextEvent(*this);
      for (auto& publish : delayed_.due(stamp(sim_.now()).toSec())) publish();
      const auto now = std::chrono::steady_clock::now();
      if (now - last_stats >= std::chrono::seconds(1)) {
        const SimTiming& t = sim_.timing();
        vs_nav_msgs::SimulatorStats s;
        s.header.stamp = stamp(sim_.now());
        s.sim_time = 1e-9 * sim_.now();
        const double wall = std::chrono::duration<double>(now - last_stats).count();
        s.real_time_factor = (stamp(sim_.now()).toSec() - sim0) / wall;
        s.images = static_cast<uint32_t>(t.images - t0.images);
        s.scans = static_cast<uint32_t>(t.scans - t0.scans);
        s.render_ms_mean = s.images ? (t.render_ms - t0.render_ms) / s.images : 0.0;
        s.scan_us_mean = s.scans ? (t.scan_us - t0.scan_us) / s.scans : 0.0;
        s.collisions = sim_.collisions();
        stats_pub_.publish(s);
        last_stats = now;
        t0 = t;
        sim0 = stamp(sim_.now()).toSec();
      }
    }
  }

  // ---- sensor outputs -------------------------------------------------------------
  void onCamera(std::int64_t t, const cv::Mat& im) override {
    const auto st = stamp(t);
    if (muted_camera_ || faults_.dropped("camera", st.toSec())) return;
    auto image = toImage(im, st, "camera_optical");
    auto info = cameraInfo(sim_.config().camera.K, st, "camera_optical", 0.0, sim_.config().camera.distortion);
    const double scale = faults_.infoScale(st.toSec());
    if (scale != 1.0) {  // a driver's camera_info of another mode than its images
      info.width = static_cast<uint32_t>(std::lround(info.width * scale));
      info.height = static_cast<uint32_t>(std::lround(info.height * scale));
    }
    later("camera", st, [this, image, info] {
      cam_pub_.publish(image);
      cam_info_pub_.publish(info);
    });
  }

  void onStereo(std::int64_t t, const cv::Mat& l, const cv::Mat& r) override {
    const auto st = stamp(t);
    if (muted_stereo_ || faults_.dropped("stereo", st.toSec())) return;
    const auto& s = sim_.config().stereo;
    const ros::Time st_right = st + ros::Duration(s.right_stamp_offset);
    auto left = toImage(l, st, "stereo_left_optical");
    auto right = toImage(r, st_right, "stereo_right_optical");
    auto left_info = cameraInfo(s.K, st, "stereo_left_optical");
    auto right_info = cameraInfo(s.K, st_right, "stereo_right_optical", -s.K.fx * s.baseline);
    later("stereo", st, [this, left, right, left_info, right_info] {
      left_pub_.publish(left);
      right_pub_.publish(right);
      left_info_pub_.publish(left_info);
      right_info_pub_.publish(right_info);
    });
  }

  void onScan(std::int64_t t, const std::vector<float>& ranges) override {
    if (muted_laser_ || faults_.dropped("laser", stamp(t).toSec())) return;
    const auto& L = sim_.config().laser.model;
    sensor_msgs::LaserScan s;
    s.header.stamp = stamp(t);
    s.header.frame_id = "laser";
    s.angle_min = static_cast<float>(L.angle_min);
    s.angle_increment = static_cast<float>(L.angle_increment);
    s.angle_max = static_cast<float>(L.angleMax());
    s.ranges = ranges;
    if (sim_.config().laser.upside_down) {
      // its beam at φ looks along −φ of the upright laser: the same ranges in reverse order
      s.angle_min = static_cast<float>(-L.angleMax());
      s.angle_max = static_cast<float>(-L.angle_min);
      std::reverse(s.ranges.begin(), s.ranges.end());
    }
    s.time_increment = 0.0f;  // the whole scan is taken at its stamp
    s.scan_time = static_cast<float>(1.0 / sim_.config().laser.rate);
    s.range_min = static_cast<float>(L.range_min);
    s.range_max = static_cast<float>(L.range_max);
    faults_.corruptScan(s.header.stamp.toSec(), s.ranges, s.range_min, s.range_max);
    later("laser", s.header.stamp, [this, s] { scan_pub_.publish(s); });
  }

  void onOdometry(std::int64_t t, const OdometryOutput& given) override {
    const auto st = stamp(t);
    const auto& m = sim_.config().odometry;
    // a fault's odometry (reset, frozen) in what is published; the truth as it is
    OdometryOutput o = given;
    o.odom_pose = faults_.odometry(st.toSec(), given.odom_pose, o.odom_twist);
    const bool odom_dropped = faults_.dropped("odom", st.toSec());
    nav_msgs::Odometry od;
    od.header.stamp = st;
    od.header.frame_id = "odom";
    od.child_frame_id = "base_link";
    od.pose.pose.position.x = o.odom_pose.x;
    od.pose.pose.position.y = o.odom_pose.y;
    od.pose.pose.orientation = yawQuat(o.odom_pose.theta);
    const OdometryCovariance cov = odometryCovariance(m, sim_.odometry().distance(), o.odom_twist);
    od.pose.covariance[0] = od.pose.covariance[7] = cov.xy;
    od.pose.covariance[14] = od.pose.covariance[21] = od.pose.covariance[28] = 1e6;  // not estimated
    od.pose.covariance[35] = cov.yaw;
    od.twist.twist.linear.x = o.odom_twist.v;
    od.twist.twist.angular.z = o.odom_twist.w;
    od.twist.covariance[0] = cov.v;
    od.twist.covariance[35] = cov.w;
    od.twist.covariance[7] = od.twist.covariance[14] = od.twist.covariance[21] = od.twist.covariance[28] = 1e6;

    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(transform(st, "odom", "base_link", planar(o.odom_pose)));
    if (map_tf_) {
      // map -> odom from the truth: a perfect localiser, for viewing. Algorithm nodes work
      // in odom and never look up map.
      const Pose2D map_odom = compose(o.true_pose, inverse(o.odom_pose));
      tf.transforms.push_back(transform(st, "map", "odom", planar(map_odom)));
    }
    if (!odom_dropped)
      later("odom", st, [this, od, tf] {
        odom_pub_.publish(od);
        tf_pub_.publish(tf);
      });

    if (ground_truth_) {
      nav_msgs::Odometry gt;
      gt.header.stamp = st;
      gt.header.frame_id = "map";
      gt.child_frame_id = "base_link";
      gt.pose.pose.position.x = o.true_pose.x;
      gt.pose.pose.position.y = o.true_pose.y;
      gt.pose.pose.orientation = yawQuat(o.true_pose.theta);
      gt.twist.twist.linear.x = o.true_twist.v;
      gt.twist.twist.angular.z = o.true_twist.w;
      gt_pub_.publish(gt);
      // decimated path for rviz
      if (path_.poses.empty() || std::hypot(o.true_pose.x - path_.poses.back().pose.position.x,
                                            o.true_pose.y - path_.poses.back().pose.position.y) > 0.05) {
        geometry_msgs::PoseStamped ps;
        ps.header = gt.header;
        ps.pose = gt.pose.pose;
        path_.poses.push_back(ps);
        if (path_.poses.size() > 20000) path_.poses.erase(path_.poses.begin());
        path_.header = gt.header;
        path_pub_.publish(path_);
      }
    }
  }

  void onCollision(std::int64_t t, const CollisionOutput& c) override {
    vs_nav_msgs::CollisionEvent e;
    e.header.stamp = stamp(t);
    e.header.frame_id = "map";
    e.robot.x = c.robot.x;
    e.robot.y = c.robot.y;
    e.robot.theta = c.robot.theta;
    e.contact.x = c.point.x();
    e.contact.y = c.point.y();
    e.object = c.object;
    e.count = c.count;
    collision_pub_.publish(e);
    ROS_WARN("collision #%u with %s at (%.3f, %.3f): robot stopped", c.count, c.object.c_str(), c.point.x(),
             c.point.y());
  }

 private:
  /// Publishes now, or as late as a delay fault on `sensor` says.
  template <class F>
  void later(const char* sensor, const ros::Time& taken, F&& publish) {
    const double d = faults_.delay(sensor, taken.toSec());
    if (d > 0) delayed_.push(taken.toSec() + d, std::function<void()>(std::forward<F>(publish)));
    else publish();
  }

  bool onInjectFault(vs_nav_msgs::InjectFault::Request& req, vs_nav_msgs::InjectFault::Response& res) {
    try {
      Fault f = parseFault(req.fault);
      f.start += stamp(sim_.now()).toSec();  // from now
      faults_.add(f);
      res.success = true;
      res.message = toString(f) + " (s of sim time)";
      ROS_WARN("simulator: fault injected: %s", res.message.c_str());
    } catch (const std::invalid_argument& e) {
      res.success = false;
      res.message = e.what();
      ROS_ERROR("simulator: %s", e.what());
    }
    return true;
  }

  ros::Time stamp(std::int64_t t) const {
    ros::Time s;
    s.fromNSec(static_cast<uint64_t>(epoch_ + t));
    return s;
  }

  void publishClock(std::int64_t t) {
    if (t == last_clock_) return;
    rosgraph_msgs::Clock c;
    c.clock = stamp(t);
    clock_pub_.publish(c);
    last_clock_ = t;
  }

  void resetPacing() { pacer_.restart(std::chrono::steady_clock::now(), sim_.now()); }

  void onCmd(const geometry_msgs::Twist::ConstPtr& m) {
    if (!sim_.command(m->linear.x, m->angular.z))
      ROS_WARN_THROTTLE(1.0, "cmd_vel with a non-finite value (v=%f, w=%f) ignored: the robot stops", m->linear.x,
                        m->angular.z);
  }

  bool onReset(std_srvs::Empty::Request&, std_srvs::Empty::Response&);
  bool onSetPose(vs_nav_msgs::SetRobotPose::Request& req, vs_nav_msgs::SetRobotPose::Response& res) {
    std::string why;
    res.success = sim_.setPose({req.pose.x, req.pose.y, req.pose.theta}, &why);
    res.message = res.success ? "ok" : why;
    if (!res.success) ROS_WARN("set_pose refused: %s", why.c_str());
    return true;
  }
  bool onSetSensor(vs_nav_msgs::SetSensorEnabled::Request& req, vs_nav_msgs::SetSensorEnabled::Response& res) {
    std::atomic<bool>* flag = req.sensor == "camera"   ? &muted_camera_
                              : req.sensor == "stereo" ? &muted_stereo_
                              : req.sensor == "laser"  ? &muted_laser_
                                                       : nullptr;
    if (!flag) {
      res.success = false;
      res.message = "unknown sensor '" + req.sensor + "' (camera, stereo, laser)";
      return true;
    }
    *flag = !req.enabled;
    res.success = true;
    res.message = req.sensor + (req.enabled ? " publishing" : " silent (fault injected)");
    ROS_WARN("simulator: %s", res.message.c_str());
    return true;
  }
  bool onRender(vs_nav_msgs::RenderCamera::Request& req, vs_nav_msgs::RenderCamera::Response& res) {
    if (!std::isfinite(req.pose.x) || !std::isfinite(req.pose.y) || !std::isfinite(req.pose.theta)) {
      res.success = false;
      res.message = "pose is not finite";
      return true;
    }
    const cv::Mat im = sim_.renderCamera({req.pose.x, req.pose.y, req.pose.theta});
    const auto st = stamp(sim_.now());
    res.image = *toImage(im, st, "camera_optical");
    res.camera_info = cameraInfo(sim_.config().camera.K, st, "camera_optical");
    for (const auto& q : sim_.posterCornersInView({req.pose.x, req.pose.y, req.pose.theta}))
      for (const auto& c : q) {
        res.poster_corners.push_back(c.x());
        res.poster_corners.push_back(c.y());
      }
    res.success = true;
    res.message = "ok";
    return true;
  }

  void publishStatic() {
    const auto& c = sim_.config();
    std::vector<geometry_msgs::TransformStamped> st;
    const ros::Time t0 = stamp(0);
    st.push_back(transform(t0, "base_link", "camera_link", mountTransform(c.camera.mount)));
    st.push_back(transform(t0, "camera_link", "camera_optical", bodyToOptical()));
    Eigen::Isometry3d laser = mountTransform(c.laser.model.mount);
    if (c.laser.upside_down) laser.rotate(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
    st.push_back(transform(t0, "base_link", "laser", laser));
    st.push_back(transform(t0, "base_link", "stereo_left_optical", mountTransform(c.stereo.mount) * bodyToOptical()));
    Eigen::Isometry3d right = Eigen::Isometry3d::Identity();
    right.translation().x() = c.stereo.baseline;
    st.push_back(transform(t0, "stereo_left_optical", "stereo_right_optical", right));
    static_tf_.sendTransform(st);
  }

  void publishWorldMarkers() { markers_pub_.publish(worldMarkers(sim_.world())); }

  ros::NodeHandle& nh_;
  Simulation& sim_;
  bool map_tf_, ground_truth_;
  std::int64_t epoch_ = 0;  // sim time of the last reset, so ROS time never goes back
  std::int64_t last_clock_ = -1;
  bool reset_requested_ = false;
  RealTimePacer pacer_;
  nav_msgs::Path path_;
  std::unique_ptr<image_transport::ImageTransport> image_transport_;
  image_transport::Publisher cam_pub_;
  ros::Publisher clock_pub_, cam_info_pub_, left_pub_, right_pub_, left_info_pub_, right_info_pub_, scan_pub_,
      odom_pub_, tf_pub_, gt_pub_, path_pub_, collision_pub_, stats_pub_, markers_pub_;
  ros::Subscriber cmd_sub_;
  ros::ServiceServer reset_srv_, pose_srv_, render_srv_, sensor_srv_, fault_srv_;
  FaultSchedule faults_;                      // injected by inject_fault, in ROS time (s)
  DelayLine<std::function<void()>> delayed_;  // messages a delay fault holds back
  std::atomic<bool> muted_camera_{false}, muted_stereo_{false}, muted_laser_{false};
  tf2_ros::StaticTransformBroadcaster static_tf_;
};

bool SimulatorNode::onReset(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
  epoch_ += sim_.now();
  sim_.reset();
  path_.poses.clear();
  faults_ = FaultSchedule();  // a new run: no fault carried over, nothing held back
  delayed_.clear();
  resetPacing();
  reset_requested_ = true;
  ROS_INFO("simulator reset to the world's start");
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "simulator");
  ros::NodeHandle nh, pnh("~");
  Params p(pnh);
  const std::string scenario_file = p.text("scenario", "");
  const std::string world_file = p.text("world", "");
  const double rate_factor = p.num("rate_factor", 1.0);
  const bool map_tf = p.flag("publish_map_odom_tf", true);
  const bool ground_truth = p.flag("publish_ground_truth", true);
  SimConfig config = readConfig(p);
  std::string errors = p.errors();
  if (world_file.empty() && scenario_file.empty())
    errors += "~world (path to a world YAML file) or ~scenario (a scenario file) is required; ";
  if (!(rate_factor >= 0) || !std::isfinite(rate_factor)) errors += "~rate_factor must be >= 0 (0 = as fast as possible); ";
  const std::string cfg_errors = validate(config);
  if (!cfg_errors.empty()) errors += cfg_errors;
  if (!errors.empty()) {
    ROS_FATAL("simulator: bad parameters: %s", errors.c_str());
    return 2;
  }
  World world;
  try {
    if (!scenario_file.empty()) {
      // the scenario's world with the robot at the scenario's start (no randomization:
      // the scenario runner writes each randomized run's world itself)
      const Scenario sc = loadScenario(scenario_file);
      world = scenarioWorld(sc);
      ROS_INFO("simulator: scenario %s: start (%.2f, %.2f, %.1f deg)", scenario_file.c_str(), sc.start.x, sc.start.y,
               sc.start.theta * 180 / M_PI);
    } else {
      world = loadWorld(world_file);
    }
  } catch (const WorldError& e) {
    ROS_FATAL("simulator: %s", e.what());
    return 2;
  }
  try {
    Simulation sim(world, config);
    SimulatorNode node(nh, pnh, sim, rate_factor, map_tf, ground_truth);
    ROS_INFO("simulator: world '%s' (%zu walls, %zu obstacles, %zu posters), %zu solid triangles, rate factor %s",
             world.name.c_str(), world.walls.size(), world.obstacles.size(), world.posters.size(),
             sim.physics().solidTriangles(), rate_factor > 0 ? std::to_string(rate_factor).c_str() : "max");
    node.spin();
  } catch (const std::exception& e) {
    ROS_FATAL("simulator: %s", e.what());
    return 3;
  }
  return 0;
}
