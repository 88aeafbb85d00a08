// The whole simulated robot, ROS-free: a unicycle base driven by velocity commands, wheel
// odometry that drifts, a rendered forward camera, a rendered stereo pair and a ray-cast
// laser, all on one deterministic sim-time schedule (integer nanoseconds).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "vs_nav_sim/camera.h"
#include "vs_nav_sim/lens_distortion.h"
#include "vs_nav_sim/geometry.h"
#include "vs_nav_sim/odometry.h"
#include "vs_nav_sim/physics.h"
#include "vs_nav_sim/renderer.h"
#include "vs_nav_sim/unicycle.h"
#include "vs_nav_sim/visibility.h"
#include "vs_nav_sim/world.h"

namespace vs_nav_sim {

struct CameraSensor {
  bool enabled = true;
  double rate = 30.0;  ///< Hz
  PinholeIntrinsics K = simulatedCamera();
  Mount mount{0.0, 0.0, 0.9, 0.0};  ///< on the robot's axis, 0.9 m up, looking forward
  double noise_stddev = 0.0;        ///< Gaussian pixel noise, grey levels (0 = off)
  /// plumb_bob k1 k2 p1 p2 k3 applied to the image and published in camera_info (all zero: a pinhole)
  std::vector<double> distortion{0, 0, 0, 0, 0};
};

struct StereoSensor {
  bool enabled = true;
  double rate = 15.0;  ///< Hz
  PinholeIntrinsics K = simulatedCamera();
  double baseline = 0.12;            ///< m, left -> right along the optical x axis
  Mount mount{0.0, 0.06, 0.9, 0.0};  ///< the *left* camera; the pair is centred on the axis
  double noise_stddev = 0.0;         ///< grey levels
  bool mono = true;                  ///< publish mono8 (true) or bgr8
  double right_stamp_offset = 0.0;   ///< s added to the right view's stamp (free-running cameras; the views stay simultaneous)
};

struct LaserSensor {
  bool enabled = true;
  double rate = 10.0;  ///< Hz
  LaserModel model;
  /// the laser mounted upside down (roll π, as on a ceiling-less robot's underside): the scan
  /// is published as such a laser measures it (beams clockwise seen from above) and the tf
  /// base_link → laser carries the roll
  bool upside_down = false;
};

struct SimConfig {
  double physics_rate = 200.0;  ///< Hz: command, integration, odometry and collision step
  double odom_rate = 50.0;      ///< Hz: odometry / ground-truth output
  double cmd_timeout = 0.5;     ///< s without a command -> the base brakes to a stop
  VelocityLimits limits;
  OdometryModel odometry;
  CameraSensor camera;
  StereoSensor stereo;
  LaserSensor laser;
  double near_clip = 0.3;       ///< m
  double far_clip = 60.0;       ///< m
  std::int64_t seed = -1;       ///< -1: use the world's seed
};

/// Returns "" or a message naming every bad parameter.
std::string validate(const SimConfig& c);

struct OdometryOutput {
  Pose2D odom_pose;  ///< odom -> base_link, from the drifting wheel odometry
  Twist2D odom_twist;
  Pose2D true_pose;  ///< map -> base_link, ground truth
  Twist2D true_twist;
};

struct CollisionOutput {
  Pose2D robot;           ///< where the robot was stopped (map)
  Eigen::Vector2d point;  ///< contact point on the obstacle (map)
  std::string object;
  std::uint32_t count = 0;
};

/// Receives the simulator's outputs as they fall due. Defaults ignore everything.
class SensorSink {
 public:
  virtual ~SensorSink() = default;
  virtual void onCamera(std::int64_t /*t_ns*/, const cv::Mat& /*bgr*/) {}
  virtual void onStereo(std::int64_t /*t_ns*/, const cv::Mat& /*left*/, const cv::Mat& /*right*/) {}
  virtual void onScan(std::int64_t /*t_ns*/, const std::vector<float>& /*ranges*/) {}
  virtual void onOdometry(std::int64_t /*t_ns*/, const OdometryOutput& /*o*/) {}
  virtual void onCollision(std::int64_t /*t_ns*/, const CollisionOutput& /*c*/) {}
};

struct SimTiming {
  double render_ms = 0.0;  ///< summed wall time of rendering (incl. noise, conversion)
  std::uint64_t images = 0;
  double scan_us = 0.0;    ///< summed wall time of laser scans
  std::uint64_t scans = 0;
};

class Simulation {
 public:
  /// Throws std::invalid_argument (bad config) or std::runtime_error (renderer).
  Simulation(World world, SimConfig config);
  ~Simulation();

  const World& world() const { return world_; }
  const SceneGeometry& geometry() const { return geometry_; }
  const SimConfig& config() const { return config_; }
  const PhysicsWorld& physics() const { return *physics_; }

  std::int64_t now() const { return now_; }
  std::int64_t nextEventTime() const;
  /// Processes every event due at nextEventTime() (physics first, then sensors).
  void processNextEvent(SensorSink& sink);
  /// Processes all events up to and including t_ns.
  void runUntil(std::int64_t t_ns, SensorSink& sink);

  /// Velocity command (base_link), taken at now(). Non-finite values are refused: the
  /// command becomes a stop and false is returned.
  bool command(double v, double w);

  /// Teleports the robot (map). Refused (false, reason) when the disc would touch anything.
  bool setPose(const Pose2D& p, std::string* why = nullptr);
  /// Back to the world's start at t = 0 with odometry, noise and counters reset.
  void reset();

  Pose2D truePose() const { return poseAt(now_); }
  Twist2D trueTwist() const { return twist_; }
  const WheelOdometry& odometry() const { return odometry_; }
  std::uint32_t collisions() const { return collisions_; }
  const SimTiming& timing() const { return timing_; }

  /// Renders the forward camera for a robot at `robot` without touching the state: the
  /// pinhole view (no lens distortion), as a rectified camera gives it.
  cv::Mat renderCamera(const Pose2D& robot);

  /// The corners (TL, TR, BR, BL of the printed image, pixels) of every poster wholly in
  /// the forward camera's view for a robot at `robot`: all four corners inside the image,
  /// the printed face towards the camera, and nothing solid between the camera's centre
  /// and any corner or the centre (walls, boxes, cylinders with their true heights:
  /// visibility.h's `posterUnoccluded`).
  std::vector<std::array<Eigen::Vector2d, 4>> posterCornersInView(const Pose2D& robot) const;

 private:
  Pose2D poseAt(std::int64_t t) const;
  void physicsStep(std::int64_t t, SensorSink& sink);
  cv::Mat renderView(const PinholeIntrinsics& K, const Eigen::Isometry3d& T, double noise, std::mt19937_64& rng);

  World world_;
  SimConfig config_;
  SceneGeometry geometry_;
  std::unique_ptr<PhysicsWorld> physics_;
  std::optional<LensDistortion> lens_;  ///< the forward camera's, when it has distortion
  std::unique_ptr<SceneRenderer> renderer_;
  std::uint64_t seed_ = 0;

  std::int64_t now_ = 0;
  std::int64_t step_time_ = 0;  // time of the last physics step
  Pose2D pose_;                 // at step_time_
  Twist2D twist_;               // held until the next physics step
  Twist2D cmd_;
  std::int64_t cmd_time_ = -1;  // -1: never commanded
  bool in_contact_ = false;
  std::uint32_t collisions_ = 0;
  WheelOdometry odometry_;
  std::mt19937_64 laser_rng_, camera_rng_, stereo_rng_;

  /// A periodic output: event k falls at round(k / rate) exactly, so rates do not drift
  /// with the rounding of a period to nanoseconds.
  struct Stream {
    double rate = 1.0;
    bool enabled = true;
    std::int64_t k = 0;
    std::int64_t next = 0;
    void restart();
    void advance();
  };
  Stream physics_stream_, odom_stream_, camera_stream_, stereo_stream_, laser_stream_;
  SimTiming timing_;
};

}  // namespace vs_nav_sim
