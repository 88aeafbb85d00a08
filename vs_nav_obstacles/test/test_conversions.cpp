#include <gtest/gtest.h>

#include "../src/ros/conversions.h"
#include "vs_nav_obstacles/analytic_scene.h"

using namespace vs_nav_obstacles;
using namespace vs_nav_obstacles::testing;

TEST(Conversions, LaserScanToScanInput) {
  sensor_msgs::LaserScan m;
  m.angle_min = -1.0f;
  m.angle_max = 1.0f;
  m.angle_increment = 0.5f;
  m.range_min = 0.1f;
  m.range_max = 4.0f;
  m.ranges = {1, 2, 3, 4, 5};
  m.intensities = {1, 2};
  const ScanInput s = toScanInput(m);
  EXPECT_FLOAT_EQ(s.angle_min, -1.0);
  EXPECT_EQ(s.ranges.size(), 5u);
  EXPECT_EQ(s.intensities, 2u);
  std::string why;
  EXPECT_EQ(validateScan(s, &why), ScanStatus::kIntensityMismatch);
}

TEST(Conversions, ObstacleArrayAndMarkers) {
  Scene s;
  s.box({2.25, 0.6}, 0.5, 0.8);
  s.box({2.25, -1.2}, 0.5, 0.8);
  ObstacleExtractor ex{ExtractorParams{}};
  const Extraction r = ex.extract(scanOf(s));
  ASSERT_EQ(r.obstacles.size(), 2u);
  std_msgs::Header h;
  h.frame_id = "base_link";
  h.stamp = ros::Time(12.5);
  const auto msg = toMsg(r, h, 10);
  EXPECT_EQ(msg.header.frame_id, "base_link");
  EXPECT_EQ(msg.status, "ok");
  ASSERT_EQ(msg.obstacles.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& o = msg.obstacles[i];
    EXPECT_EQ(o.id, i);
    EXPECT_EQ(o.points.size(), r.obstacles[i].points.size());
    EXPECT_EQ(o.control_points.size(), r.obstacles[i].spline.vertices().size());
    EXPECT_EQ(o.curve.size(), std::size_t(10 * (o.control_points.size() - 1) + 1));
    EXPECT_EQ(o.convex_chain.size(), r.obstacles[i].convex.size());
    EXPECT_EQ(o.knots.size(), r.obstacles[i].spline.vertices().size());
    EXPECT_NEAR(o.distance, std::hypot(o.closest.x, o.closest.y), 1e-9);
    EXPECT_EQ(o.free_side, 1);
  }
  MarkerStyle st;
  const auto markers = toMarkers(r, h, st);
  ASSERT_FALSE(markers.markers.empty());
  EXPECT_EQ(markers.markers[0].action, visualization_msgs::Marker::DELETEALL);
  std::set<std::string> ns;
  for (const auto& m : markers.markers) ns.insert(m.ns);
  for (const char* n : {"points", "polygonal_chain", "convex_chain", "bspline", "envelope_xi0", "envelope_xi_plus", "ids"})
    EXPECT_TRUE(ns.count(n)) << n;
  // an empty extraction still clears the old markers
  const auto cleared = toMarkers(Extraction{}, h, st);
  ASSERT_EQ(cleared.markers.size(), 1u);
  EXPECT_EQ(cleared.markers[0].action, visualization_msgs::Marker::DELETEALL);
}
