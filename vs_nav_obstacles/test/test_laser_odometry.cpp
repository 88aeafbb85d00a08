// Laser odometry: point-to-line scan matching and the fused heading, on scans cast
// analytically in a room (walls and a box as segments).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "vs_nav_obstacles/laser_odometry.h"

using namespace vs_nav_obstacles;

namespace {

struct Segment {
  Vec2 a, b;
};

/// An 8 x 5 m room with a 0.5 x 0.6 m box, as the thesis's experiment.
std::vector<Segment> room() {
  std::vector<Segment> s;
  auto box = [&](double x0, double y0, double x1, double y1) {
    s.push_back({{x0, y0}, {x1, y0}});
    s.push_back({{x1, y0}, {x1, y1}});
    s.push_back({{x1, y1}, {x0, y1}});
    s.push_back({{x0, y1}, {x0, y0}});
  };
  box(-1.5, -2.5, 6.5, 2.5);
  box(2.35, -0.25, 2.85, 0.35);
  return s;
}

/// The simulator's laser: 683 beams over 240 deg, 5 m, σ noise.
ScanInput castScan(const std::vector<Segment>& world, const Pose2D& laser, double noise, std::mt19937& rng,
                   double range_max = 5.0) {
  ScanInput s;
  s.angle_increment = 2.0 * M_PI / 1024;
  s.angle_min = -341 * s.angle_increment;
  s.angle_max = s.angle_min + 682 * s.angle_increment;
  s.range_min = 0.02;
  s.range_max = range_max;
  std::normal_distribution<double> n(0.0, noise);
  for (int i = 0; i < 683; ++i) {
    const double a = laser.theta + s.angle_min + i * s.angle_increment;
    const Vec2 o(laser.x, laser.y), d(std::cos(a), std::sin(a));
    double best = std::numeric_limits<double>::infinity();
    for (const Segment& g : world) {
      const Vec2 e = g.b - g.a;
      const double den = d.x() * (-e.y()) - d.y() * (-e.x());
      if (std::abs(den) < 1e-12) continue;
      const Vec2 w = g.a - o;
      const double t = (w.x() * (-e.y()) - w.y() * (-e.x())) / den;  // along the beam
      const double u = (d.x() * w.y() - d.y() * w.x()) / den;          // along the segment
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    const double r = best + (noise > 0 ? n(rng) : 0.0);
    s.ranges.push_back(r <= range_max ? static_cast<float>(r) : std::numeric_limits<float>::infinity());
  }
  return s;
}

Pose2D laserAt(const Pose2D& robot, const Pose2D& mount) { return compose(robot, mount); }

const Pose2D kMount{0.20, 0.0, 0.0};

}  // namespace

TEST(ScanMatch, ExactScansGiveTheMotionExactly) {
  std::mt19937 rng(1);
  const auto w = room();
  const Pose2D a{0.5, -1.0, 0.3}, b{0.62, -0.95, 0.41};
  const MatchScan key = matchScanOf(castScan(w, a, 0.0, rng)), cur = matchScanOf(castScan(w, b, 0.0, rng));
  const Pose2D truth = between(a, b);
  const ScanMatch m = matchScans(key, cur, Pose2D{}, ScanMatchParams{});
  ASSERT_TRUE(m.ok) << m.reason;
  EXPECT_NEAR(m.T_key_cur.theta, truth.theta, 3e-5);  // the lines fitted across the box's corners
  EXPECT_NEAR(m.T_key_cur.x, truth.x, 1e-3);
  EXPECT_NEAR(m.T_key_cur.y, truth.y, 1e-3);
  EXPECT_LT(m.rms, 2e-3);
}

// A turn on the spot re-samples every wall at other points: point-to-point ICP sticks to the
// old samples (a bias towards no turn of up to half a beam, 0.18 deg); point-to-line does not
// (what is left, < 0.006 deg, comes from the lines fitted near corners).
TEST(ScanMatch, TurnsOnTheSpotAreNotPulledTowardsTheBeamGrid) {
  std::mt19937 rng(2);
  const auto w = room();
  for (double turn : {0.01, 0.0025, 0.04, 0.2}) {
    const Pose2D a{4.0, 1.0, 2.0}, b{4.0, 1.0, 2.0 + turn};
    const MatchScan key = matchScanOf(castScan(w, a, 0.0, rng)), cur = matchScanOf(castScan(w, b, 0.0, rng));
    const ScanMatch m = matchScans(key, cur, Pose2D{}, ScanMatchParams{});
    ASSERT_TRUE(m.ok) << turn << ": " << m.reason;
    EXPECT_NEAR(m.T_key_cur.theta, turn, 1e-4) << turn;
  }
}

// 1 cm range noise over ~500 pairs at ~2.5 m: ~0.015 deg per match.
TEST(ScanMatch, NoisyScansWithOutliersGiveTheRotationToHundredthsOfADegree) {
  std::mt19937 rng(3);
  const auto w = room();
  std::uniform_real_distribution<double> u(0.1, 5.0);
  double worst = 0, sum = 0;
  for (int k = 0; k < 20; ++k) {
    const Pose2D a{1.0 + 0.2 * k, -1.5 + 0.1 * k, 0.3 * k}, b = compose(a, Pose2D{0.05, 0.01, 0.06});
    ScanInput sa = castScan(w, a, 0.01, rng), sb = castScan(w, b, 0.01, rng);
    for (int i = 0; i < 683; i += 150) sb.ranges[static_cast<std::size_t>(i)] = static_cast<float>(u(rng));  // outliers
    const ScanMatch m = matchScans(matchScanOf(sa), matchScanOf(sb), Pose2D{}, ScanMatchParams{});
    ASSERT_TRUE(m.ok) << k << ": " << m.reason;
    worst = std::max(worst, std::abs(m.T_key_cur.theta - 0.06));
    sum += std::abs(m.T_key_cur.theta - 0.06);
  }
  EXPECT_LT(worst * 180 / M_PI, 0.08) << "mean " << sum / 20 * 180 / M_PI;  // measured 0.052
  EXPECT_LT(sum / 20 * 180 / M_PI, 0.025);                                    // measured 0.016
}

TEST(ScanMatch, RefusesWhatItCannotMatch) {
  std::mt19937 rng(4);
  const auto w = room();
  const MatchScan key = matchScanOf(castScan(w, Pose2D{0, 0, 0}, 0.0, rng));
  // nearly nothing in range: too few points
  const MatchScan far = matchScanOf(castScan(w, Pose2D{0, 0, 0}, 0.0, rng, 0.5));
  const ScanMatch a = matchScans(key, far, Pose2D{}, ScanMatchParams{});
  EXPECT_FALSE(a.ok);
  EXPECT_NE(a.reason.find("too few points"), std::string::npos) << a.reason;
  // another room entirely: few pairs, a large residual
  std::vector<Segment> other{{{-0.7, -3.0}, {-0.7, 3.0}}, {{0.9, 2.0}, {3.0, -2.5}}};
  const ScanMatch b = matchScans(key, matchScanOf(castScan(other, Pose2D{0, 0, 0}, 0.0, rng)), Pose2D{}, ScanMatchParams{});
  EXPECT_FALSE(b.ok);
  EXPECT_FALSE(b.reason.empty());
  // an invalid scan has no points
  ScanInput bad = castScan(w, Pose2D{}, 0.0, rng);
  bad.angle_increment = -1;
  EXPECT_TRUE(matchScanOf(bad).points.empty());
}

// A turn of 540 deg in the room on wheels whose heading is 3 % off and noisy: the fused
// heading follows the scans, its distance the wheels.
TEST(LaserOdometry, HoldsTheHeadingTheWheelsLose) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  const auto w = room();
  LaserOdometry lo(LaserOdometryParams{}, kMount);
  Pose2D truth{4.0, -1.0, 0.0}, wheel = truth;
  int matched = 0, scans = 0;
  double driven = 0;
  for (int k = 0; k < 260; ++k) {
    // 10 Hz: turn 0.6 rad/s for 16 s (550 deg), then drive 0.3 m/s for 3 m on a slight curve
    const Pose2D step = k < 160 ? Pose2D{0, 0, 0.06} : Pose2D{0.03, 0, 0.002};
    truth = compose(truth, step);
    driven += step.x;
    wheel = compose(wheel, Pose2D{step.x * 1.01, 0, step.theta * 1.03 + 0.01 * std::sqrt(std::abs(step.theta) + 1e-4) * n(rng)});
    const LaserOdometry::Update u = lo.addScan(castScan(w, laserAt(truth, kMount), 0.01, rng), wheel);
    ++scans;
    matched += u.matched;
    EXPECT_EQ(u.heading_from_scans, k == 0 || u.matched);  // the first scan: the origin
  }
  // both started at the truth's first pose
  const Pose2D fused = *lo.poseAt(wheel);
  const double heading_error = std::abs(wrapAngle(fused.theta - truth.theta)) * 180 / M_PI;
  const double wheel_error = std::abs(wrapAngle(wheel.theta - truth.theta)) * 180 / M_PI;
  EXPECT_GT(matched, scans - 5);
  EXPECT_GT(wheel_error, 10.0);  // 3 % of 550 deg
  EXPECT_LT(heading_error, 0.3);
  // the distance is the wheels' (1 % long), along the fused heading
  const Pose2D start{4.0, -1.0, 0.0};
  EXPECT_NEAR(std::hypot(fused.x - start.x, fused.y - start.y), 1.01 * std::hypot(truth.x - start.x, truth.y - start.y),
              0.02 * driven + 0.05);
}

TEST(LaserOdometry, FallsBackToTheWheelsWhereTheScanSeesNothing) {
  std::mt19937 rng(6);
  const auto w = room();
  LaserOdometry lo(LaserOdometryParams{}, kMount);
  Pose2D wheel{0, 0, 0};
  EXPECT_TRUE(lo.addScan(castScan(w, laserAt(wheel, kMount), 0.0, rng), wheel).heading_from_scans);  // the origin
  // the scans see nothing (everything beyond a 0.3 m range): the wheels' motion, said so
  ScanInput empty = castScan(w, laserAt(wheel, kMount), 0.0, rng, 0.3);
  wheel = compose(wheel, Pose2D{0.05, 0, 0.1});
  const LaserOdometry::Update u = lo.addScan(empty, wheel);
  EXPECT_FALSE(u.matched);
  EXPECT_FALSE(u.heading_from_scans);
  EXPECT_NE(u.reason.find("wheels"), std::string::npos) << u.reason;
  EXPECT_NEAR(u.pose.theta, 0.1, 1e-12);
  EXPECT_NEAR(u.pose.x, 0.05, 1e-12);
  // a match far from the wheels' turn is refused (a wrong pairing of a symmetric room)
  LaserOdometryParams p;
  p.max_heading_gap = 0.01;
  LaserOdometry strict(p, kMount);
  Pose2D t{1, 0, 0};
  strict.addScan(castScan(w, laserAt(t, kMount), 0.0, rng), t);
  const Pose2D moved = compose(t, Pose2D{0, 0, 0.1});
  const LaserOdometry::Update v = strict.addScan(castScan(w, laserAt(moved, kMount), 0.0, rng), compose(t, Pose2D{0, 0, 0.13}));
  EXPECT_FALSE(v.matched);
  EXPECT_NE(v.reason.find("max_heading_gap"), std::string::npos) << v.reason;
}

TEST(LaserOdometry, RejectsBadParameters) {
  LaserOdometryParams p;
  p.match.max_correspondence = 0;
  p.key_max_angle = -1;
  EXPECT_THROW(LaserOdometry(p, kMount), std::invalid_argument);
  const std::string e = validate(p);
  EXPECT_NE(e.find("max_correspondence"), std::string::npos);
  EXPECT_NE(e.find("key_max_angle"), std::string::npos);
  EXPECT_THROW(LaserOdometry(LaserOdometryParams{}, Pose2D{NAN, 0, 0}), std::invalid_argument);
  EXPECT_FALSE(LaserOdometry(LaserOdometryParams{}, kMount).poseAt(Pose2D{}).has_value());
}

TEST(LaserOdometry, WheelPoseAtAScanStamp) {
  WheelPoses poses;
  ASSERT_TRUE(poses.add(1.0, {0, 0, 3.1}));
  ASSERT_TRUE(poses.add(1.02, {0.02, 0, -3.1}));
  ASSERT_TRUE(poses.add(1.04, {0.04, 0.01, -3.0}));
  EXPECT_FALSE(poses.add(1.03, {0, 0, 0}));  // before the newest: refused, nothing kept
  EXPECT_EQ(poses.size(), 3u);
  const auto mid = poseAtStamp(poses, 1.01);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->x, 0.01, 1e-12);
  EXPECT_NEAR(std::abs(mid->theta), M_PI, 1e-9);  // across ±pi the short way
  EXPECT_NEAR(poseAtStamp(poses, 1.04)->y, 0.01, 1e-12);
  EXPECT_NEAR(poseAtStamp(poses, 1.0)->theta, 3.1, 1e-12);
  EXPECT_FALSE(poseAtStamp(poses, 0.99).has_value());
  EXPECT_FALSE(poseAtStamp(poses, 1.05).has_value());
  EXPECT_FALSE(poseAtStamp(WheelPoses{}, 1.0).has_value());
}

TEST(LaserOdometry, TheHeadingGoesOutOnlyWhileTheScansMatchAndAreFresh) {
  HeadingFreshness f(0.5, false);
  EXPECT_NE(f.whyNot(0.0), "");  // no scan yet
  f.scanProcessed(1.0, true);
  EXPECT_EQ(f.whyNot(1.2), "");
  EXPECT_NE(f.whyNot(1.6).find("max_scan_age"), std::string::npos);  // the scans stopped
  f.scanProcessed(2.0, false);
  EXPECT_NE(f.whyNot(2.1).find("not matched"), std::string::npos);
  f.scanProcessed(2.1, true);
  f.scanLost();  // a scan refused or dropped since
  EXPECT_NE(f.whyNot(2.2), "");
  f.scanProcessed(2.3, true);
  f.reset();  // the wheel odometry went back in time
  EXPECT_NE(f.whyNot(2.4), "");
  HeadingFreshness always(0.5, true);
  EXPECT_EQ(always.whyNot(100.0), "");
}
