// The laser's 3-D mounting: level upright, yawed, upside down (roll π: turned back, not
// mirrored), tilted (refused).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "vs_nav_obstacles/laser_mounting.h"

using namespace vs_nav_obstacles;

namespace {

Eigen::Matrix3d rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// A scan of 9 beams over ±60° with distinct ranges.
ScanInput scan() {
  ScanInput s;
  s.angle_min = -M_PI / 3;
  s.angle_increment = M_PI / 12;
  s.angle_max = s.angle_min + 8 * s.angle_increment;
  s.range_min = 0.05;
  s.range_max = 10.0;
  for (int k = 0; k < 9; ++k) s.ranges.push_back(1.0f + 0.25f * k);
  return s;
}

/// Beam k's point in the base frame through the full 3-D mounting (the truth).
Eigen::Vector2d truth(const ScanInput& s, int k, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  const double a = s.angle_min + k * s.angle_increment, r = s.ranges[k];
  const Eigen::Vector3d p = R * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.0) + t;
  return p.head<2>();
}

/// The same beams as the 2-D pipeline places them: the upright scan at the mounting's pose.
std::vector<Eigen::Vector2d> placed(const ScanInput& s, const LaserMounting& m) {
  std::vector<Eigen::Vector2d> out;
  const ScanInput u = upright(s, m);
  for (std::size_t j = 0; j < u.ranges.size(); ++j) {
    const double a = m.pose.theta + u.angle_min + double(j) * u.angle_increment, r = u.ranges[j];
    out.emplace_back(m.pose.x + r * std::cos(a), m.pose.y + r * std::sin(a));
  }
  return out;
}

}  // namespace

TEST(LaserMounting, EveryLevelMountingPlacesTheBeamsWhereTheyAre) {
  const Eigen::Vector3d t(0.2, -0.05, 0.3);
  for (const double roll : {0.0, M_PI, -M_PI})
    for (const double yaw : {0.0, 0.5, M_PI / 2, -2.0, M_PI})
      for (const double lean : {0.0, 0.02}) {  // within max_tilt
        const Eigen::Matrix3d R = rpy(roll + lean, 0.0, yaw);
        const LaserMounting m = laserMounting(R, t);
        SCOPED_TRACE(testing::Message() << "roll " << roll << " yaw " << yaw << " lean " << lean);
        ASSERT_TRUE(m.ok) << m.error;
        EXPECT_EQ(m.upside_down, std::abs(roll) > 1.0);
        EXPECT_NEAR(m.tilt, lean, 1e-9);
        const ScanInput s = scan();
        const auto p = placed(s, m);
        ASSERT_EQ(p.size(), s.ranges.size());
        // beam k of the scan is placed at index k (upright) or n-1-k (upside down)
        for (int k = 0; k < 9; ++k) {
          const int j = m.upside_down ? 8 - k : k;
          EXPECT_LT((p[std::size_t(j)] - truth(s, k, R, t)).norm(), 0.01 * s.ranges[k] + 1e-9) << "beam " << k;
        }
        // the upright scan is a valid scan (angles rising)
        std::string why;
        EXPECT_EQ(validateScan(upright(s, m), &why), ScanStatus::kOk) << why;
      }
}

TEST(LaserMounting, AnUpsideDownLaserIsNotMirrored) {
  // a wall 1 m to the robot's left: an upside-down laser sees it at -90 deg in its own frame
  const Eigen::Matrix3d R = rpy(M_PI, 0.0, 0.0);
  const LaserMounting m = laserMounting(R, Eigen::Vector3d(0, 0, 0.2));
  ASSERT_TRUE(m.ok);
  ScanInput s;
  s.angle_min = -M_PI / 2;
  s.angle_increment = M_PI / 2;
  s.angle_max = M_PI / 2;
  s.range_min = 0.05;
  s.range_max = 10;
  s.ranges = {1.0f, 5.0f, 3.0f};  // laser frame: -90 deg 1 m, ahead 5 m, +90 deg 3 m
  const auto p = placed(s, m);
  // in the base frame the 1 m return is on the left (+y), the 3 m one on the right
  EXPECT_NEAR(p[2].y(), 1.0, 1e-9);
  EXPECT_NEAR(p[0].y(), -3.0, 1e-9);
  EXPECT_NEAR(p[1].x(), 5.0, 1e-9);
}

TEST(LaserMounting, ATiltedOrBrokenMountingIsRefusedWithItsReason) {
  const Eigen::Vector3d t(0.1, 0, 0.3);
  for (const auto& R : {rpy(0.0, 0.2, 0.0), rpy(0.15, 0.0, 0.3), rpy(M_PI, 0.1, 0.0)}) {
    const LaserMounting m = laserMounting(R, t);
    EXPECT_FALSE(m.ok);
    EXPECT_NE(m.error.find("leans"), std::string::npos) << m.error;
  }
  Eigen::Matrix3d bad = Eigen::Matrix3d::Identity();
  bad(0, 0) = std::nan("");
  EXPECT_FALSE(laserMounting(bad, t).ok);
  EXPECT_NE(laserMounting(bad, t).error.find("not finite"), std::string::npos);
  // a looser bound accepts the lean it covers
  EXPECT_TRUE(laserMounting(rpy(0.0, 0.2, 0.0), t, 0.25).ok);
}
