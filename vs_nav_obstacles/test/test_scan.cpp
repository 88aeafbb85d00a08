#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "vs_nav_obstacles/analytic_scene.h"
#include "vs_nav_obstacles/scan.h"
#include "vs_nav_obstacles/scan_text.h"
#include "vs_nav_obstacles/segmentation.h"

using namespace vs_nav_obstacles;
using namespace vs_nav_obstacles::testing;

namespace {
ScanInput tiny(std::vector<float> r) {
  ScanInput s;
  s.angle_min = -0.1;
  s.angle_increment = 0.01;
  s.angle_max = s.angle_min + (r.size() - 1) * s.angle_increment;
  s.range_min = 0.1;
  s.range_max = 10.0;
  s.ranges = std::move(r);
  return s;
}
}  // namespace

TEST(Scan, InvalidReadingsNeverBecomePointsAndBreakTheSequence) {
  const float nan = std::nanf(""), inf = std::numeric_limits<float>::infinity();
  const ScanInput s = tiny({1.0f, nan, 1.0f, inf, 1.0f, -inf, 1.0f, 0.05f, 1.0f, 11.0f, 1.0f, 1.0f});
  ScanConverter c;
  std::vector<ScanPoint> pts;
  c.convert(s, Pose2D{}, pts);
  ASSERT_EQ(pts.size(), 7u);
  const int beams[] = {0, 2, 4, 6, 8, 10, 11};
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(pts[i].beam, beams[i]);
    EXPECT_NEAR(pts[i].laser.norm(), 1.0, 1e-6);  // never at the origin nor at max range
    EXPECT_EQ(pts[i].gap_before, i != 6) << i;
  }
}

TEST(Scan, PointsInLaserAndBaseFrames) {
  const ScanInput s = tiny({2.0f, 2.0f, 2.0f});
  ScanConverter c;
  std::vector<ScanPoint> pts;
  c.convert(s, Pose2D{0.2, 0.1, M_PI / 2}, pts);
  ASSERT_EQ(pts.size(), 3u);
  const double a = -0.1;  // (2.1)
  EXPECT_NEAR(pts[0].laser.x(), 2 * std::cos(a), 1e-6);
  EXPECT_NEAR(pts[0].laser.y(), 2 * std::sin(a), 1e-6);
  EXPECT_NEAR(pts[0].base.x(), 0.2 - 2 * std::sin(a), 1e-6);
  EXPECT_NEAR(pts[0].base.y(), 0.1 + 2 * std::cos(a), 1e-6);
}

TEST(Scan, ValidationNamesTheProblem) {
  std::string m;
  ScanInput s = tiny({1, 1, 1});
  EXPECT_EQ(validateScan(s, &m), ScanStatus::kOk);
  EXPECT_EQ(validateScan(tiny({}), &m), ScanStatus::kEmpty);
  s.angle_increment = 0;
  EXPECT_EQ(validateScan(s, &m), ScanStatus::kBadGeometry);
  EXPECT_NE(m.find("angle_increment"), std::string::npos);
  s = tiny({1, 1, 1});
  s.angle_increment = -0.01;
  EXPECT_EQ(validateScan(s, &m), ScanStatus::kBadGeometry);
  s = tiny({1, 1, 1});
  s.angle_max = 1.0;
  EXPECT_EQ(validateScan(s, &m), ScanStatus::kBadGeometry);
  EXPECT_NE(m.find("inconsistent"), std::string::npos) << m;
  s = tiny({1, 1, 1});
  s.intensities = 2;
  EXPECT_EQ(validateScan(s, &m), ScanStatus::kIntensityMismatch);
  EXPECT_NE(m.find("intensities"), std::string::npos);
  s = tiny({std::nanf(""), 0.01f, 20.f});
  EXPECT_EQ(validateScan(s, &m), ScanStatus::kNoValidReading);
  s = tiny({1, 1, 1});
  s.range_max = 0.05;
  EXPECT_EQ(validateScan(s, &m), ScanStatus::kBadRangeLimits);
}

TEST(Filter, RemovesSpikesKeepsEdgesAndGrazingSurfaces) {
  // flat at 2 m with a spike at beam 5 and a dip at beam 12; a real step at beam 20;
  // a surface seen at a grazing angle (steadily rising by 0.15 m per beam) from beam 26
  std::vector<float> r(40, 2.0f);
  r[5] = 3.0f;
  r[12] = 1.2f;
  for (int i = 20; i < 26; ++i) r[i] = 1.0f;
  for (int i = 26; i < 40; ++i) r[i] = 1.0f + 0.15f * (i - 25);
  ScanInput s = tiny(r);
  s.angle_max = s.angle_min + 39 * s.angle_increment;
  ScanConverter c;
  std::vector<ScanPoint> pts, out;
  c.convert(s, Pose2D{}, pts);
  filterIsolatedPoints(pts, 0.1, out);
  std::vector<int> kept;
  for (const auto& p : out) kept.push_back(p.beam);
  EXPECT_EQ(std::count(kept.begin(), kept.end(), 5), 0);
  EXPECT_EQ(std::count(kept.begin(), kept.end(), 12), 0);
  // everything else stays, but the last point: its only neighbour jumps (a missing one counts as a jump)
  EXPECT_EQ(kept.size(), 37u);
  EXPECT_EQ(std::count(kept.begin(), kept.end(), 30), 1);
  // a removed spike does not break the surface it sat on
  for (const auto& p : out)
    if (p.beam == 6 || p.beam == 13) {
      EXPECT_FALSE(p.gap_before);
    }
}

TEST(Segmentation, SuccessiveEdgeFollowingAndMinimumSize) {
  std::vector<float> r(30, 2.0f);
  for (int i = 10; i < 20; ++i) r[i] = 2.5f;  // 0.5 m jump: a new cluster
  r[25] = 1.0f;
  r[26] = 1.0f;  // two points: dropped
  ScanInput s = tiny(r);
  s.angle_max = s.angle_min + 29 * s.angle_increment;
  ScanConverter c;
  std::vector<ScanPoint> pts;
  c.convert(s, Pose2D{}, pts);
  std::vector<Cluster> cl;
  segmentSEF(pts, 0.2, 3, cl);
  ASSERT_EQ(cl.size(), 4u);
  EXPECT_EQ(cl[0].size(), 10);
  EXPECT_EQ(cl[1].size(), 10);
  EXPECT_EQ(cl[2].size(), 5);
  EXPECT_EQ(cl[3].size(), 3);
}

TEST(Segmentation, MergeRuleUsesTheAngularGap) {
  MergeParams p;  // 0.035 rad, 0.2 m, 0.6 m
  auto run = [&](double gap_rad, double jump) {
    // cluster A at 2 m; cluster B after an angular gap and a range jump
    std::vector<ScanPoint> pts;
    for (int i = 0; i < 5; ++i) {
      ScanPoint q;
      q.angle = float(0.01 * i);
      q.range = 2.0f;
      q.laser = Eigen::Vector2f(2 * std::cos(q.angle), 2 * std::sin(q.angle));
      q.beam = i;
      pts.push_back(q);
    }
    for (int i = 0; i < 5; ++i) {
      ScanPoint q;
      q.angle = float(0.04 + gap_rad + 0.01 * i);
      q.range = float(2.0 + jump);
      q.laser = Eigen::Vector2f(q.range * std::cos(q.angle), q.range * std::sin(q.angle));
      q.beam = 10 + i;
      q.gap_before = i == 0;
      pts.push_back(q);
    }
    std::vector<Cluster> cl{{0, 5}, {5, 10}};
    mergeClusters(pts, p, cl);
    return cl.size();
  };
  EXPECT_EQ(run(0.0, 0.5), 1u);   // small gap, 0.5 m apart < 0.6: one obstacle
  EXPECT_EQ(run(0.0, 0.7), 2u);   // small gap, 0.7 m > 0.6
  EXPECT_EQ(run(0.07, 0.0), 1u);  // large gap (0.08 rad ~ 0.16 m at 2 m) < 0.2 m
  EXPECT_EQ(run(0.2, 0.0), 2u);   // large gap, 0.42 m apart > 0.2 m
}

// ---- a scan as a line of text (scan_text.h) ------------------------------------------------

TEST(ScanText, ALineGivesItsScan) {
  const ScanTextLine t = parseScanLine("  -1.5 0.5 0.02 5.0 3 1.0 inf nan\r");
  ASSERT_EQ(t.error, "");
  EXPECT_FALSE(t.comment);
  EXPECT_DOUBLE_EQ(t.scan.angle_min, -1.5);
  EXPECT_DOUBLE_EQ(t.scan.angle_max, -0.5);
  ASSERT_EQ(t.scan.ranges.size(), 3u);
  EXPECT_TRUE(std::isinf(t.scan.ranges[1]));
  EXPECT_TRUE(std::isnan(t.scan.ranges[2]));
  EXPECT_TRUE(parseScanLine("   ").comment);
  EXPECT_TRUE(parseScanLine(" # a comment").comment);
  EXPECT_EQ(parseScanLine("0 0.1 0 5 0").scan.ranges.size(), 0u);
}

TEST(ScanText, ABadLineSaysWhy) {
  EXPECT_NE(parseScanLine("0 0.1 0 5").error.find("need angle_min"), std::string::npos);
  EXPECT_NE(parseScanLine("0 0.1 0 5 2 1.0").error.find("n = 2.000000 but 1 ranges follow"), std::string::npos);
  EXPECT_NE(parseScanLine("0 0.1 0 5 x 1.0").error.find("not a number near 'x 1.0'"), std::string::npos);
  // n huge, negative, fractional or not finite: refused before any cast (undefined there)
  for (const char* n : {"1e300", "-1", "2.5", "nan", "inf", "1e6"})
    EXPECT_NE(parseScanLine(std::string("0 0.1 0 5 ") + n + " 1 2").error.find("ranges follow"), std::string::npos)
        << n;
  // a range beyond float's: infinite, not undefined
  const ScanTextLine big = parseScanLine("0 0.1 0 5 1 -1e300");
  ASSERT_EQ(big.error, "");
  EXPECT_TRUE(std::isinf(big.scan.ranges[0]) && big.scan.ranges[0] < 0);
  // an embedded NUL is not the line's end
  EXPECT_NE(parseScanLine(std::string("0 0.1 0 5 1 1\0 2", 16)).error, "");
}
