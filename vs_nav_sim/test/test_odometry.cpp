#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "vs_nav_sim/odometry.h"
#include "vs_nav_sim/unicycle.h"

using namespace vs_nav_sim;

namespace {

/// Drives 10 m straight in 5 ms steps of 0.5 m/s; returns the odometry pose.
Pose2D straight10m(const OdometryModel& m, std::uint64_t seed) {
  WheelOdometry odo(m, seed);
  const double v = 0.5, dt = 0.005;
  for (int i = 0; i < 4000; ++i) odo.update(v * dt, 0.0);
  return odo.pose();
}

}  // namespace

TEST(Odometry, ExactWhenPerfect) {
  OdometryModel m{1.0, 1.0, 0.0, 0.0, 0.0};
  WheelOdometry odo(m, 1);
  Pose2D truth;
  for (int i = 0; i < 2000; ++i) {
    odo.update(0.3 * 0.005, -0.4 * 0.005);
    truth = unicycleStep(truth, 0.3, -0.4, 0.005);
  }
  EXPECT_NEAR(odo.pose().x, truth.x, 1e-9);
  EXPECT_NEAR(odo.pose().y, truth.y, 1e-9);
  EXPECT_NEAR(odo.pose().theta, truth.theta, 1e-9);
}

TEST(Odometry, DriftStatisticsMatchTheModel) {
  OdometryModel m;
  m.linear_scale = 1.02;
  m.heading_drift = 0.01;  // rad/m
  m.linear_noise = 0.01;   // m/sqrt(m)
  m.angular_noise = 0.0;
  const int runs = 400;
  std::vector<double> dist, heading;
  for (int r = 0; r < runs; ++r) {
    const Pose2D p = straight10m(m, 1000 + r);
    // distance along the (curved) odometry path ~ |p| for small heading drift
    dist.push_back(std::hypot(p.x, p.y));
    heading.push_back(p.theta);
  }
  const double mean_d = std::accumulate(dist.begin(), dist.end(), 0.0) / runs;
  double var_d = 0;
  for (double d : dist) var_d += (d - mean_d) * (d - mean_d);
  const double sd_d = std::sqrt(var_d / (runs - 1));
  const double mean_h = std::accumulate(heading.begin(), heading.end(), 0.0) / runs;
  // scale error: 2 % of 10 m; the chord of the slowly turning path is shorter by ~L θ²/24
  EXPECT_NEAR(mean_d, 10.2 * (1 - 0.1 * 0.1 / 24), 3 * 0.0316 / std::sqrt(runs) + 1e-3);
  // random walk: 1 cm / sqrt(m) over 10 m -> 3.16 cm
  EXPECT_NEAR(sd_d, 0.01 * std::sqrt(10.0), 0.005);
  // heading drift: 0.01 rad per metre actually travelled
  EXPECT_NEAR(mean_h, 0.01 * 10.0, 1e-6);
}

TEST(Odometry, ItReallyDriftsWithDefaults) {
  const Pose2D p = straight10m(OdometryModel{}, 3);
  EXPECT_GT(std::abs(p.theta), 0.02);  // default 0.005 rad/m + scale
  EXPECT_GT(std::abs(std::hypot(p.x, p.y) - 10.0), 0.05);
}

TEST(Odometry, Validation) {
  OdometryModel m;
  EXPECT_TRUE(validate(m).empty());
  m.linear_scale = 0.0;
  EXPECT_NE(validate(m).find("linear_scale"), std::string::npos);
}

TEST(Odometry, TheCovarianceGrowsAsTheDriftModelSays) {
  OdometryModel m;  // 1 % scale, 0.005 rad/m drift, 0.01 m/sqrt(m) noise
  const auto c1 = odometryCovariance(m, 1.0, {0.3, 0.0}), c4 = odometryCovariance(m, 4.0, {0.3, 0.0});
  EXPECT_NEAR(c1.xy, 0.01 * 0.01 * 1 + 0.01 * 0.01, 1e-12);  // noise² d + (scale error d)²
  EXPECT_NEAR(c4.xy, 0.01 * 0.01 * 4 + 0.04 * 0.04, 1e-12);
  EXPECT_NEAR(c4.yaw, std::pow(0.005 * 4, 2) + 0.01 * 0.01 * 4, 1e-12);
  EXPECT_NEAR(c1.v, std::pow(0.01 + 0.01 * 0.3, 2), 1e-12);
  EXPECT_NEAR(c1.w, 1e-4, 1e-12);  // not turning: the floor of 0.01 rad/s
  EXPECT_GT(odometryCovariance(m, 0.0, {}).xy, 0.0);  // never zero, even standing still
  m.linear_scale = m.angular_scale = 1.0;
  m.heading_drift = m.linear_noise = m.angular_noise = 0.0;
  EXPECT_EQ(odometryCovariance(m, 10.0, {0.5, 1.0}).xy, 0.0);  // a perfect odometry claims none
}
