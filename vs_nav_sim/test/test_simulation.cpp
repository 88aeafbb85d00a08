#include <functional>

#include <gtest/gtest.h>

#include "vs_nav_sim/pacing.h"
#include "vs_nav_sim/simulation.h"

using namespace vs_nav_sim;

namespace {

const std::string kWorlds = std::string(VS_NAV_SIM_DIR) + "/worlds";

/// Records every output, and a running hash of them.
struct Recorder : SensorSink {
  int cameras = 0, stereos = 0, scans = 0, odoms = 0;
  std::vector<CollisionOutput> collisions;
  std::vector<std::int64_t> collision_times;
  std::uint64_t hash = 1469598103934665603ULL;
  OdometryOutput last_odom;
  std::vector<float> last_scan;
  void mix(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) hash = (hash ^ b[i]) * 1099511628211ULL;
  }
  void mixMat(const cv::Mat& m) {
    for (int r = 0; r < m.rows; ++r) mix(m.ptr(r), m.cols * m.elemSize());
  }
  void onCamera(std::int64_t t, const cv::Mat& im) override {
    ++cameras;
    mix(&t, sizeof t);
    mixMat(im);
  }
  void onStereo(std::int64_t t, const cv::Mat& l, const cv::Mat& r) override {
    ++stereos;
    mix(&t, sizeof t);
    mixMat(l);
    mixMat(r);
  }
  void onScan(std::int64_t t, const std::vector<float>& r) override {
    ++scans;
    mix(&t, sizeof t);
    mix(r.data(), r.size() * sizeof(float));
    last_scan = r;
  }
  void onOdometry(std::int64_t t, const OdometryOutput& o) override {
    ++odoms;
    mix(&t, sizeof t);
    mix(&o, sizeof o);
    last_odom = o;
  }
  void onCollision(std::int64_t t, const CollisionOutput& c) override {
    collisions.push_back(c);
    collision_times.push_back(t);
  }
};

SimConfig laserOnly() {
  SimConfig c;
  c.camera.enabled = false;
  c.stereo.enabled = false;
  return c;
}

constexpr std::int64_t kSec = 1000000000LL;

/// Drives a scripted sequence of (duration s, v, w) segments, commanding at 20 Hz.
void drive(Simulation& sim, SensorSink& sink, const std::vector<std::array<double, 3>>& script) {
  for (const auto& seg : script) {
    const std::int64_t end = sim.now() + static_cast<std::int64_t>(seg[0] * kSec);
    while (sim.now() < end) {
      sim.command(seg[1], seg[2]);
      sim.runUntil(std::min(end, sim.now() + kSec / 20), sink);
    }
  }
}

}  // namespace

TEST(Simulation, SensorsAtTheirRates) {
  Simulation sim(loadWorld(kWorlds + "/thesis_experiment.yaml"), SimConfig{});
  Recorder rec;
  sim.runUntil(2 * kSec, rec);
  EXPECT_EQ(rec.cameras, 60);
  EXPECT_EQ(rec.stereos, 30);
  EXPECT_EQ(rec.scans, 20);
  EXPECT_EQ(rec.odoms, 100);
}

TEST(Simulation, SameSeedSameOutputsDifferentSeedDifferentNoise) {
  const World w = loadWorld(kWorlds + "/thesis_experiment.yaml");
  SimConfig c;
  c.camera.noise_stddev = 2.0;
  const std::vector<std::array<double, 3>> script = {{1.0, 0.3, 0.0}, {1.0, 0.2, 0.4}, {0.5, 0.0, -0.8}};
  auto run = [&](std::int64_t seed) {
    SimConfig cc = c;
    cc.seed = seed;
    Simulation sim(w, cc);
    Recorder rec;
    drive(sim, rec, script);
    return rec.hash;
  };
  const auto a = run(-1), b = run(-1), d = run(99);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, d);
}

TEST(Simulation, ResetReproducesTheRun) {
  Simulation sim(loadWorld(kWorlds + "/corridor.yaml"), laserOnly());
  Recorder r1, r2;
  drive(sim, r1, {{2.0, 0.4, 0.1}});
  sim.reset();
  EXPECT_EQ(sim.now(), 0);
  drive(sim, r2, {{2.0, 0.4, 0.1}});
  EXPECT_EQ(r1.hash, r2.hash);
}

TEST(Simulation, CommandMovesTheRobotAsCommanded) {
  SimConfig c = laserOnly();
  c.limits.max_acc_v = 1.0;
  Simulation sim(loadWorld(kWorlds + "/thesis_experiment.yaml"), c);
  Recorder rec;
  drive(sim, rec, {{2.0, 0.3, 0.0}});
  // ramp 0 -> 0.3 m/s at 1 m/s² (0.3 s, 4.5 cm), then 1.7 s at 0.3; commands apply from
  // the next 5 ms physics step
  const double expected = 0.5 * 0.3 * 0.3 + 0.3 * (2.0 - 0.3 - 0.005);
  EXPECT_NEAR(sim.truePose().x, expected, 2e-3);
  EXPECT_NEAR(sim.truePose().y, 0.0, 1e-9);
  EXPECT_NEAR(sim.trueTwist().v, 0.3, 1e-9);
  // turning in place
  drive(sim, rec, {{1.0, 0.0, 0.0}});
  const double th0 = sim.truePose().theta;
  drive(sim, rec, {{2.0, 0.0, 0.5}});
  EXPECT_NEAR(wrapAngle(sim.truePose().theta - th0), 0.5 * (2.0 - 0.5 / 3.0 / 2 - 0.005), 0.01);
}

TEST(Simulation, StopsWhenCommandsStop) {
  Simulation sim(loadWorld(kWorlds + "/thesis_experiment.yaml"), laserOnly());
  Recorder rec;
  drive(sim, rec, {{1.0, 0.4, 0.0}});
  const double x0 = sim.truePose().x;
  sim.command(0.4, 0.0);
  sim.runUntil(sim.now() + kSec / 2 - kSec / 100, rec);  // still within the timeout
  EXPECT_GT(sim.trueTwist().v, 0.39);
  sim.runUntil(sim.now() + kSec, rec);
  EXPECT_EQ(sim.trueTwist().v, 0.0);
  const double x1 = sim.truePose().x;
  sim.runUntil(sim.now() + kSec, rec);
  EXPECT_EQ(sim.truePose().x, x1);
  EXPECT_GT(x1, x0);
}

TEST(Simulation, NonFiniteCommandIsRefusedAndStops) {
  Simulation sim(loadWorld(kWorlds + "/thesis_experiment.yaml"), laserOnly());
  Recorder rec;
  drive(sim, rec, {{1.0, 0.4, 0.0}});
  EXPECT_FALSE(sim.command(std::nan(""), 0.0));
  sim.runUntil(sim.now() + kSec, rec);
  EXPECT_EQ(sim.trueTwist().v, 0.0);
  EXPECT_FALSE(sim.command(0.1, std::numeric_limits<double>::infinity()));
}

TEST(Simulation, DrivingIntoABoxRaisesOneCollisionAndStops) {
  // thesis world: box 0 spans x in [2.35, 2.85] on the robot's path
  Simulation sim(loadWorld(kWorlds + "/thesis_experiment.yaml"), laserOnly());
  Recorder rec;
  drive(sim, rec, {{12.0, 0.5, 0.0}});
  ASSERT_EQ(rec.collisions.size(), 1u);
  EXPECT_EQ(rec.collisions[0].object, "obstacle[0]");
  EXPECT_EQ(rec.collisions[0].count, 1u);
  EXPECT_EQ(sim.collisions(), 1u);
  EXPECT_NEAR(rec.collisions[0].point.x(), 2.35, 0.01);
  // stopped at the last free pose, touching within a few millimetres, and it stays there
  // while the command keeps pushing
  EXPECT_NEAR(sim.truePose().x, 2.35 - 0.25, 0.005);
  const double x_stop = sim.truePose().x;
  drive(sim, rec, {{1.0, 0.5, 0.0}});
  EXPECT_NEAR(sim.truePose().x, x_stop, 1e-3);
  sim.runUntil(sim.now() + kSec, rec);
  EXPECT_EQ(sim.trueTwist().v, 0.0);
  EXPECT_LE(sim.truePose().x, 2.35 - 0.25 + 5e-4);
  EXPECT_GE(sim.physics().clearance(sim.truePose(), 1.0), 0.0);
  // backing away is allowed; the wheel odometry did not count the blocked time
  drive(sim, rec, {{1.0, -0.3, 0.0}});
  EXPECT_LT(sim.truePose().x, 2.0);
  EXPECT_EQ(sim.collisions(), 1u);
}

TEST(Simulation, SetPoseRefusesPosesInsideObstacles) {
  Simulation sim(loadWorld(kWorlds + "/thesis_experiment.yaml"), laserOnly());
  std::string why;
  EXPECT_FALSE(sim.setPose({2.6, 0.05, 0.0}, &why));
  EXPECT_NE(why.find("obstacle[0]"), std::string::npos) << why;
  EXPECT_TRUE(sim.setPose({1.0, 1.0, 1.0}, &why));
  EXPECT_NEAR(sim.truePose().x, 1.0, 1e-12);
  EXPECT_FALSE(sim.setPose({std::nan(""), 0, 0}, &why));
}

TEST(Simulation, OdometryDriftsFromTruth) {
  Simulation sim(loadWorld(kWorlds + "/corridor.yaml"), laserOnly());
  Recorder rec;
  drive(sim, rec, {{10.0, 0.5, 0.0}});
  const auto& o = rec.last_odom;
  EXPECT_NEAR(o.true_pose.x, sim.truePose().x, 0.02);
  EXPECT_GT(std::hypot(o.odom_pose.x - o.true_pose.x, o.odom_pose.y - o.true_pose.y), 0.02);
}

TEST(Simulation, BadConfigIsRefusedWithItsName) {
  SimConfig c;
  c.stereo.baseline = 0.0;
  c.stereo.right_stamp_offset = 0.2;
  c.laser.model.beams = 0;
  try {
    Simulation sim(loadWorld(kWorlds + "/thesis_experiment.yaml"), c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stereo/baseline"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("stereo/right_stamp_offset"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("beams"), std::string::npos) << e.what();
  }
}

TEST(RealTimePacer, AnEventIsDueAfterItsSimulatedTimeOverTheRateFactor) {
  RealTimePacer twice(2.0);
  const auto t0 = RealTimePacer::Clock::now();
  twice.restart(t0, 5'000'000'000);
  EXPECT_TRUE(twice.paced());
  EXPECT_EQ(twice.due(5'000'000'000), t0);
  EXPECT_EQ(twice.due(6'000'000'000) - t0, std::chrono::milliseconds(500));
  twice.restart(t0 + std::chrono::seconds(10), 0);  // a reset: simulated time from 0 again
  EXPECT_EQ(twice.due(1'000'000'000) - t0, std::chrono::milliseconds(10500));
  EXPECT_FALSE(RealTimePacer(0.0).paced());
}
