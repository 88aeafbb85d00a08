#include <random>

#include <gtest/gtest.h>

#include "vs_nav_sim/world_geometry.h"
#include "vs_nav_sim/geometry.h"
#include "vs_nav_sim/physics.h"

using namespace vs_nav_sim;

namespace {

const std::string kWorlds = std::string(VS_NAV_SIM_DIR) + "/worlds";

World boxWorld() {
  return parseWorld(R"(
name: box
robot: {start: [0, 0, 0]}
obstacles:
  - {type: box, center: [2.0, 0.0], size: [0.5, 1.0, 0.6]}
  - {type: cylinder, center: [0.0, 2.0], radius: 0.3, height: 1.0}
  - {type: box, center: [-1.5, -1.5], size: [0.4, 0.8, 1.0], yaw_deg: 30}
)", "box.yaml", kWorlds);
}

LaserModel noiseless() {
  LaserModel m;
  m.range_noise = 0.0;
  m.outlier_rate = 0.0;
  m.mount = Mount{0.0, 0.0, 0.3, 0.0};
  return m;
}

void compareWithAnalytic(const World& w, const Pose2D& robot, const LaserModel& m, double tol) {
  SceneGeometry g = buildGeometry(w);
  PhysicsWorld phys(g, w.robot.radius, w.robot.height);
  const auto ranges = phys.castScan(robot, m);
  const Pose2D laser = compose(robot, Pose2D{m.mount.x, m.mount.y, m.mount.yaw});
  int hits = 0;
  for (int i = 0; i < m.beams; ++i) {
    const double a = laser.theta + m.angle_min + i * m.angle_increment;
    const auto h = analyticHit(w, {laser.x, laser.y}, a, m.mount.z);
    const double truth = h.range;
    // A faceted cylinder departs from the circle by <= 0.1 mm along the normal; a ray
    // grazing it sees that divided by cos(incidence). Beyond 75 degrees (and for the beams
    // whose analytic hit is at the range limit) the comparison says nothing about the caster.
    if (h.curved && h.cos_incidence < 0.26) continue;
    if (std::abs(truth - m.range_max) < 2e-3) continue;
    if (truth > m.range_max) {
      EXPECT_TRUE(std::isinf(ranges[i]) && ranges[i] > 0) << "beam " << i << " got " << ranges[i];
      continue;
    }
    ++hits;
    ASSERT_NEAR(ranges[i], truth, tol) << "beam " << i << " angle " << a;
  }
  EXPECT_GT(hits, 0);
}

}  // namespace

TEST(Laser, BoxAndCylinderAgreeWithAnalyticGeometry) {
  LaserModel m = noiseless();
  m.angle_min = -M_PI;
  m.angle_increment = 2 * M_PI / 1440;
  m.beams = 1440;
  compareWithAnalytic(boxWorld(), {0, 0, 0}, m, 1e-3);
  compareWithAnalytic(boxWorld(), {0.3, -0.4, 2.0}, m, 1e-3);
}

TEST(Laser, ShippedWorldsAgreeWithAnalyticGeometryFromRandomPoses) {
  std::mt19937 rng(3);
  for (const char* name : {"thesis_experiment", "corridor", "office"}) {
    const World w = loadWorld(kWorlds + "/" + name + ".yaml");
    const SceneGeometry g = buildGeometry(w);
    std::uniform_real_distribution<double> X(g.min.x(), g.max.x()), Y(g.min.y(), g.max.y()), T(-M_PI, M_PI);
    int tried = 0;
    for (int k = 0; k < 200 && tried < 8; ++k) {
      const Pose2D p{X(rng), Y(rng), T(rng)};
      if (analyticDistance(w, {p.x, p.y}) < 0.4) continue;
      SCOPED_TRACE(std::string(name) + " pose " + std::to_string(p.x) + "," + std::to_string(p.y));
      LaserModel m = noiseless();
      compareWithAnalytic(w, p, m, 1e-3);
      ++tried;
    }
    EXPECT_EQ(tried, 8) << name;
  }
}

TEST(Laser, NoReturnIsPlusInfAndTooCloseIsMinusInf) {
  const World w = parseWorld("name: e\nrobot: {start: [0,0,0]}\nobstacles: [{type: box, center: [0.5, 0], size: [0.1, 0.1, 1]}]\n",
                             "e.yaml", kWorlds);
  const SceneGeometry g = buildGeometry(w);
  PhysicsWorld phys(g, 0.25, 1.0);
  LaserModel m = noiseless();
  m.range_min = 0.5;
  const auto r = phys.castScan({0, 0, 0}, m);
  EXPECT_TRUE(std::isinf(r[341]) && r[341] < 0) << r[341];  // straight ahead at 0.45 m < range_min
  EXPECT_TRUE(std::isinf(r[0]) && r[0] > 0);
}

TEST(Laser, CoherentCastEqualsIndependentRays) {
  const World w = loadWorld(kWorlds + "/office.yaml");
  const SceneGeometry g = buildGeometry(w);
  PhysicsWorld phys(g, w.robot.radius, w.robot.height);
  LaserModel m = noiseless();
  const Pose2D robot{0.5, 0.2, 0.1};
  const auto r = phys.castScan(robot, m);
  for (int i = 0; i < m.beams; ++i) {
    const double a = robot.theta + m.angle_min + i * m.angle_increment;
    double d = phys.castRay({robot.x, robot.y, m.mount.z}, {std::cos(a), std::sin(a), 0}, m.range_max);
    if (std::isinf(d)) EXPECT_TRUE(std::isinf(r[i]));
    else EXPECT_NEAR(r[i], d, 1e-5) << i;
  }
}

TEST(Laser, NoiseStatistics) {
  LaserModel m = noiseless();
  m.range_noise = 0.01;
  m.outlier_rate = 0.05;
  std::mt19937_64 rng(42);
  const int n = 200000;
  std::vector<float> r(n, 2.0f);
  m.beams = n;
  addLaserNoise(r, m, rng);
  double sum = 0, sq = 0;
  int outliers = 0, inliers = 0;
  for (float x : r) {
    if (std::abs(x - 2.0) > 0.08) {
      ++outliers;
      continue;
    }
    ++inliers;
    sum += x - 2.0;
    sq += (x - 2.0) * (x - 2.0);
  }
  const double mean = sum / inliers, sd = std::sqrt(sq / inliers - mean * mean);
  EXPECT_NEAR(mean, 0.0, 2e-4);
  EXPECT_NEAR(sd, 0.01, 3e-4);
  // outliers uniform in [range_min, range_max]: ~1/... land within 0.08 m of the truth
  EXPECT_NEAR(double(outliers) / n, 0.05 * (1 - 0.16 / (5.0 - 0.02)), 0.003);
}

TEST(Laser, ValidationNamesTheProblem) {
  LaserModel m;
  EXPECT_TRUE(validate(m).empty());
  m.angle_increment = 0;
  EXPECT_NE(validate(m).find("angle_increment"), std::string::npos);
  m = LaserModel{};
  m.range_max = 0.01;
  EXPECT_NE(validate(m).find("range_max"), std::string::npos);
}

TEST(Collision, ContactAndClearanceAgreeWithAnalyticDistance) {
  const World w = boxWorld();
  const SceneGeometry g = buildGeometry(w);
  PhysicsWorld phys(g, 0.25, 1.0);
  // box front face at x = 1.75: disc of radius 0.25 centred at x touches at x = 1.5
  for (double x : {0.5, 1.0, 1.3, 1.45, 1.49}) {
    const Contact c = phys.contact({x, 0, 0}, 1.0);
    EXPECT_FALSE(c.hit) << x;
    EXPECT_NEAR(c.distance, 1.5 - x, 2e-3) << x;
    EXPECT_NEAR(phys.clearance({x, 0, 0}, 1.0), 1.5 - x, 2e-3) << x;
    EXPECT_EQ(g.owners[c.owner], "obstacle[0]");
    EXPECT_NEAR(c.point.x(), 1.75, 2e-3);
  }
  for (double x : {1.51, 1.6, 2.0}) EXPECT_TRUE(phys.contact({x, 0, 0}).hit) << x;
  // random poses: clearance agrees with the analytic distance (cylinder faceted to 0.2 mm)
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-3, 3);
  int n = 0;
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector2d p(U(rng), U(rng));
    const double truth = analyticDistance(w, p) - 0.25;
    if (truth < 0.0 || truth > 0.9) continue;
    EXPECT_NEAR(phys.clearance({p.x(), p.y(), 0}, 1.0), truth, 3e-3) << p.transpose();
    ++n;
  }
  EXPECT_GT(n, 30);
}
