#include "vs_nav_sim/simulation.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace vs_nav_sim {
namespace {

constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

double ms(std::chrono::steady_clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

void checkRate(std::ostringstream& os, double r, const char* name, double max) {
  if (!(r > 0.0) || !(r <= max)) os << name << " must be in (0, " << max << "] Hz (got " << r << "); ";
}

void checkMount(std::ostringstream& os, const Mount& m, const char* name) {
  if (!std::isfinite(m.x) || !std::isfinite(m.y) || !std::isfinite(m.z) || !std::isfinite(m.yaw) ||
      std::abs(m.x) > 5 || std::abs(m.y) > 5 || m.z < 0 || m.z > 5)
    os << name << " mount must be finite, within 5 m of base_link and above the floor; ";
}

}  // namespace

void Simulation::Stream::restart() {
  k = 0;
  advance();
}

void Simulation::Stream::advance() {
  ++k;
  next = enabled ? static_cast<std::int64_t>(std::llround(1e9 * static_cast<double>(k) / rate)) : kNever;
}

std::string validate(const SimConfig& c) {
  std::ostringstream os;
  checkRate(os, c.physics_rate, "physics_rate", 10000);
  checkRate(os, c.odom_rate, "odom_rate", 1000);
  if (!(c.cmd_timeout > 0) || !std::isfinite(c.cmd_timeout)) os << "cmd_timeout must be > 0 s; ";
  const auto lim = validate(c.limits);
  if (!lim.empty()) os << "robot/" << lim;
  const auto odo = validate(c.odometry);
  if (!odo.empty()) os << "odometry/" << odo;
  if (c.camera.enabled) {
    checkRate(os, c.camera.rate, "camera/rate", 200);
    const auto k = validateForRendering(c.camera.K);
    if (!k.empty()) os << "camera: " << k << "; ";
    checkMount(os, c.camera.mount, "camera");
  }
  if (!(c.camera.noise_stddev >= 0 && c.camera.noise_stddev < 100)) os << "camera/noise_stddev must be in [0, 100); ";
  if (c.camera.enabled && hasDistortion(c.camera.distortion) && validateForRendering(c.camera.K).empty()) {
    try {
      LensDistortion(c.camera.K, c.camera.distortion);
    } catch (const std::invalid_argument& e) {
      os << e.what() << "; ";
    }
  } else if (c.camera.distortion.size() != 5) {
    os << "camera/distortion must be 5 numbers (plumb_bob k1 k2 p1 p2 k3); ";
  }
  if (c.stereo.enabled) {
    checkRate(os, c.stereo.rate, "stereo/rate", 200);
    const auto k = validateForRendering(c.stereo.K);
    if (!k.empty()) os << "stereo: " << k << "; ";
    if (!(c.stereo.baseline > 0.005 && c.stereo.baseline < 2.0)) os << "stereo/baseline must be in (0.005, 2) m (got " << c.stereo.baseline << "); ";
    checkMount(os, c.stereo.mount, "stereo");
  }
  if (!(c.stereo.noise_stddev >= 0 && c.stereo.noise_stddev < 100)) os << "stereo/noise_stddev must be in [0, 100); ";
  if (!(std::abs(c.stereo.right_stamp_offset) <= 0.1)) os << "stereo/right_stamp_offset must be within ±0.1 s; ";
  if (c.laser.enabled) {
    checkRate(os, c.laser.rate, "laser/rate", 200);
    const auto l = validate(c.laser.model);
    if (!l.empty()) os << "laser/" << l;
    checkMount(os, c.laser.model.mount, "laser");
  }
  if (!(c.near_clip >= 0.1) || !(c.far_clip > c.near_clip) || !std::isfinite(c.far_clip))
    os << "need 0.1 <= near_clip < far_clip (got " << c.near_clip << ", " << c.far_clip << "); ";
  return os.str();
}

Simulation::Simulation(World world, SimConfig config)
    : world_(std::move(world)),
      config_(std::move(config)),
      odometry_(config_.odometry, 0) {
  const auto err = validate(config_);
  if (!err.empty()) throw std::invalid_argument(err);
  geometry_ = buildGeometry(world_);
  physics_ = std::make_unique<PhysicsWorld>(geometry_, world_.robot.radius, world_.robot.height);
  if (hasDistortion(config_.camera.distortion)) lens_.emplace(config_.camera.K, config_.camera.distortion);
  physics_stream_.rate = config_.physics_rate;
  odom_stream_.rate = config_.odom_rate;
  camera_stream_ = Stream{config_.camera.rate, config_.camera.enabled};
  stereo_stream_ = Stream{config_.stereo.rate, config_.stereo.enabled};
  laser_stream_ = Stream{config_.laser.rate, config_.laser.enabled};
  seed_ = config_.seed >= 0 ? static_cast<std::uint64_t>(config_.seed) : world_.seed;
  reset();
}

Simulation::~Simulation() = default;

void Simulation::reset() {
  now_ = 0;
  step_time_ = 0;
  pose_ = world_.robot.start;
  twist_ = Twist2D{};
  cmd_ = Twist2D{};
  cmd_time_ = -1;
  in_contact_ = false;
  collisions_ = 0;
  // independent streams, so that switching one sensor off leaves the others' noise as it was
  odometry_.reset(seed_ * 7919 + 1);
  laser_rng_.seed(seed_ * 7919 + 2);
  camera_rng_.seed(seed_ * 7919 + 3);
  stereo_rng_.seed(seed_ * 7919 + 4);
  for (Stream* s : {&physics_stream_, &odom_stream_, &camera_stream_, &stereo_stream_, &laser_stream_}) s->restart();
  timing_ = SimTiming{};
}

std::int64_t Simulation::nextEventTime() const {
  return std::min({physics_stream_.next, odom_stream_.next, camera_stream_.next, stereo_stream_.next, laser_stream_.next});
}

Pose2D Simulation::poseAt(std::int64_t t) const {
  return unicycleStep(pose_, twist_.v, twist_.w, 1e-9 * static_cast<double>(t - step_time_));
}

bool Simulation::command(double v, double w) {
  cmd_time_ = now_;
  if (!std::isfinite(v) || !std::isfinite(w)) {
    cmd_ = Twist2D{};
    return false;
  }
  cmd_ = Twist2D{v, w};
  return true;
}

bool Simulation::setPose(const Pose2D& p, std::string* why) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) {
    if (why) *why = "pose is not finite";
    return false;
  }
  const Contact c = physics_->contact(p, 0.0);
  if (c.hit) {
    if (why) *why = "the robot's disc would touch " + (c.owner >= 0 ? geometry_.owners[c.owner] : std::string("the world"));
    return false;
  }
  // poses in between steps: re-anchor the integration at now
  pose_ = Pose2D{p.x, p.y, wrapAngle(p.theta)};
  step_time_ = now_;
  twist_ = Twist2D{};
  cmd_ = Twist2D{};
  in_contact_ = false;
  return true;
}

void Simulation::physicsStep(std::int64_t t, SensorSink& sink) {
  const double dt = 1e-9 * static_cast<double>(t - step_time_);
  const Pose2D next = unicycleStep(pose_, twist_.v, twist_.w, dt);
  const Contact c = physics_->contact(next, 0.02);
  if (c.hit) {
    // stop at the last free pose; one event per contact episode
    twist_ = Twist2D{};
    step_time_ = t;
    if (!in_contact_) {
      ++collisions_;
      CollisionOutput out;
      out.robot = pose_;
      out.point = c.point;
      out.object = c.owner >= 0 ? geometry_.owners[static_cast<std::size_t>(c.owner)] : "world";
      out.count = collisions_;
      sink.onCollision(t, out);
    }
    in_contact_ = true;
  } else {
    odometry_.update(twist_.v * dt, twist_.w * dt);
    pose_ = next;
    step_time_ = t;
    if (in_contact_ && c.distance > 0.01) in_contact_ = false;  // moved clear again
  }
  // the command held for the next step; brake when it is stale
  const bool fresh = cmd_time_ >= 0 && 1e-9 * static_cast<double>(t - cmd_time_) <= config_.cmd_timeout;
  const Twist2D target = fresh ? cmd_ : Twist2D{};
  twist_ = applyLimits(twist_, target, config_.limits, 1.0 / config_.physics_rate);
}

cv::Mat Simulation::renderView(const PinholeIntrinsics& K, const Eigen::Isometry3d& T, double noise,
                               std::mt19937_64& rng) {
  if (!renderer_) renderer_ = std::make_unique<SceneRenderer>(geometry_, config_.near_clip, config_.far_clip);
  cv::Mat im = renderer_->render(K, T);
  if (noise > 0) {
    cv::RNG cvrng(rng());
    cv::Mat n(im.size(), CV_16SC3);
    cvrng.fill(n, cv::RNG::NORMAL, 0.0, noise);
    cv::Mat out;
    cv::add(im, n, out, cv::noArray(), CV_8UC3);
    im = out;
  }
  return im;
}

cv::Mat Simulation::renderCamera(const Pose2D& robot) {
  return renderView(config_.camera.K, opticalInWorld(robot, config_.camera.mount), 0.0, camera_rng_);
}

std::vector<std::array<Eigen::Vector2d, 4>> Simulation::posterCornersInView(const Pose2D& robot) const {
  std::vector<std::array<Eigen::Vector2d, 4>> out;
  const auto T = opticalInWorld(robot, config_.camera.mount);
  const auto& K = config_.camera.K;
  for (const auto& p : world_.posters) {
    const auto c = posterCorners(p);
    std::array<Eigen::Vector2d, 4> q;
    bool in = true;
    for (int k = 0; k < 4 && in; ++k) {
      const auto m = project(K, T, c[k]);
      in = m && m->x() >= 0 && m->y() >= 0 && m->x() <= K.width - 1 && m->y() <= K.height - 1;
      if (in) q[k] = *m;
    }
    // the printed face must look towards the camera, and nothing solid stand in between
    const Eigen::Vector3d to_cam = T.translation() - p.center;
    if (in && to_cam.dot(Eigen::Vector3d(std::cos(p.yaw), std::sin(p.yaw), 0)) > 0 &&
        posterUnoccluded(*physics_, p, T.translation()))
      out.push_back(q);
  }
  return out;
}

void Simulation::processNextEvent(SensorSink& sink) {
  const std::int64_t t = nextEventTime();
  now_ = t;
  if (physics_stream_.next == t) {
    physicsStep(t, sink);
    physics_stream_.advance();
  }
  const Pose2D pose = poseAt(t);
  if (odom_stream_.next == t) {
    OdometryOutput o;
    o.odom_pose = odometry_.pose();
    o.odom_twist = Twist2D{odometry_.reportedV(twist_.v), odometry_.reportedW(twist_.v, twist_.w)};
    o.true_pose = pose;
    o.true_twist = twist_;
    sink.onOdometry(t, o);
    odom_stream_.advance();
  }
  if (laser_stream_.next == t) {
    const auto t0 = std::chrono::steady_clock::now();
    auto ranges = physics_->castScan(pose, config_.laser.model);
    addLaserNoise(ranges, config_.laser.model, laser_rng_);
    timing_.scan_us += 1e3 * ms(std::chrono::steady_clock::now() - t0);
    ++timing_.scans;
    sink.onScan(t, ranges);
    laser_stream_.advance();
  }
  if (camera_stream_.next == t) {
    const auto t0 = std::chrono::steady_clock::now();
    cv::Mat im = renderView(config_.camera.K, opticalInWorld(pose, config_.camera.mount),
                            config_.camera.noise_stddev, camera_rng_);
    if (lens_) im = lens_->apply(im);
    timing_.render_ms += ms(std::chrono::steady_clock::now() - t0);
    ++timing_.images;
    sink.onCamera(t, im);
    camera_stream_.advance();
  }
  if (stereo_stream_.next == t) {
    const auto t0 = std::chrono::steady_clock::now();
    const Eigen::Isometry3d T_left = opticalInWorld(pose, config_.stereo.mount);
    const Eigen::Isometry3d T_right = T_left * Eigen::Translation3d(config_.stereo.baseline, 0.0, 0.0);
    cv::Mat left = renderView(config_.stereo.K, T_left, config_.stereo.noise_stddev, stereo_rng_);
    cv::Mat right = renderView(config_.stereo.K, T_right, config_.stereo.noise_stddev, stereo_rng_);
    if (config_.stereo.mono) {
      cv::cvtColor(left, left, cv::COLOR_BGR2GRAY);
      cv::cvtColor(right, right, cv::COLOR_BGR2GRAY);
    }
    timing_.render_ms += ms(std::chrono::steady_clock::now() - t0);
    timing_.images += 2;
    sink.onStereo(t, left, right);
    stereo_stream_.advance();
  }
}

void Simulation::runUntil(std::int64_t t_ns, SensorSink& sink) {
  while (nextEventTime() <= t_ns) processNextEvent(sink);
  now_ = std::max(now_, t_ns);
}

}  // namespace vs_nav_sim
