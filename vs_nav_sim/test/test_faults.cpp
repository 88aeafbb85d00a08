// The fault schedule (faults.h) and the delay line: the text of each fault read back, bad
// texts refused saying why, and each kind doing what it says at the times it says.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "vs_nav_sim/delay_line.h"
#include "vs_nav_sim/faults.h"

using namespace vs_nav_sim;

TEST(Faults, EachTextIsReadBack) {
  const Fault f = parseFault("camera@9");
  EXPECT_EQ(f.sensor, "camera");
  EXPECT_EQ(f.kind, FaultKind::kSilent);
  EXPECT_DOUBLE_EQ(f.start, 9.0);
  EXPECT_TRUE(std::isinf(f.duration));
  const Fault d = parseFault("laser:delay=0.3@5+20");
  EXPECT_EQ(d.kind, FaultKind::kDelay);
  EXPECT_DOUBLE_EQ(d.value, 0.3);
  EXPECT_DOUBLE_EQ(d.start, 5.0);
  EXPECT_DOUBLE_EQ(d.duration, 20.0);
  EXPECT_EQ(toString(d), "laser:delay=0.3@5+20");
  EXPECT_EQ(parseFault("odom:freeze+3").start, 0.0);  // no START: from now (the service's)
  for (const char* t : {"camera:drop=0.3", "laser:outliers=0.2@10+1", "odom:jump@12", "camera:resize=0.5@10",
                        "stereo:silent@1+2"})
    EXPECT_EQ(toString(parseFault(t)).substr(0, 6), std::string(t).substr(0, 6)) << t;
}

TEST(Faults, BadTextsAreRefusedSayingWhy) {
  const auto why = [](const std::string& t) {
    try {
      parseFault(t);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(why("gps@1").find("unknown sensor 'gps'"), std::string::npos);
  EXPECT_NE(why("camera:jump@1").find("jump is for odom only"), std::string::npos);
  EXPECT_NE(why("camera:drop@1").find("drop needs =VALUE"), std::string::npos);
  EXPECT_NE(why("camera:drop=1.5").find("drop's VALUE must be in [0, 1]"), std::string::npos);
  EXPECT_NE(why("laser:delay=0").find("delay's VALUE must be in (0, 5]"), std::string::npos);
  EXPECT_NE(why("laser:silent=1").find("silent takes no VALUE"), std::string::npos);
  EXPECT_NE(why("camera@x").find("START must be a number"), std::string::npos);
  EXPECT_NE(why("camera@-1").find("START must be >= 0"), std::string::npos);
  EXPECT_NE(why("camera@1+0").find("DURATION must be > 0"), std::string::npos);
  EXPECT_NE(why("camera:drop=nan").find("VALUE must be a number"), std::string::npos);
}

TEST(Faults, SilenceAndDropsOnlyWithinTheirWindow) {
  FaultSchedule s(7);
  s.add(parseFault("laser:silent@9+2"));
  s.add(parseFault("camera:drop=0.3@0"));
  EXPECT_FALSE(s.dropped("laser", 8.99));
  EXPECT_TRUE(s.dropped("laser", 9.0));
  EXPECT_TRUE(s.dropped("laser", 10.99));
  EXPECT_FALSE(s.dropped("laser", 11.0));
  int dropped = 0;
  for (int i = 0; i < 10000; ++i) dropped += s.dropped("camera", 1.0 + i * 0.01);
  EXPECT_NEAR(dropped / 10000.0, 0.3, 0.02);
  EXPECT_FALSE(s.dropped("odom", 1.0));
}

TEST(Faults, DelaysOutliersAndTheCameraInfosSize) {
  FaultSchedule s;
  s.add(parseFault("camera:delay=0.15@0"));
  s.add(parseFault("laser:outliers=0.2@10+1"));
  s.add(parseFault("camera:resize=0.5@10"));
  EXPECT_DOUBLE_EQ(s.delay("camera", 3.0), 0.15);
  EXPECT_DOUBLE_EQ(s.delay("laser", 3.0), 0.0);
  std::vector<float> ranges(1000, 2.0f);
  EXPECT_EQ(s.corruptScan(9.0, ranges, 0.05f, 30.0f), 0);
  const int n = s.corruptScan(10.5, ranges, 0.05f, 30.0f);
  EXPECT_NEAR(n, 200, 45);
  int changed = 0;
  for (float r : ranges) {
    EXPECT_GE(r, 0.05f);
    EXPECT_LE(r, 30.0f);
    changed += r != 2.0f;
  }
  EXPECT_EQ(changed, n);
  EXPECT_DOUBLE_EQ(s.infoScale(9.9), 1.0);
  EXPECT_DOUBLE_EQ(s.infoScale(10.0), 0.5);
}

TEST(Faults, AnOdometryResetReOriginsItAndAFreezeHoldsIt) {
  FaultSchedule s;
  s.add(parseFault("odom:jump@12"));
  s.add(parseFault("odom:freeze@20+3"));
  Twist2D tw{0.3, 0.1};
  const Pose2D before = s.odometry(11.0, Pose2D{2.0, 1.0, 0.5}, tw);
  EXPECT_DOUBLE_EQ(before.x, 2.0);
  const Pose2D at = s.odometry(12.0, Pose2D{2.5, 1.2, 0.6}, tw);  // the reset: zero there
  EXPECT_NEAR(at.x, 0, 1e-12);
  EXPECT_NEAR(at.y, 0, 1e-12);
  EXPECT_NEAR(at.theta, 0, 1e-12);
  const Pose2D after = s.odometry(13.0, Pose2D{2.5 + std::cos(0.6), 1.2 + std::sin(0.6), 0.6}, tw);  // 1 m ahead
  EXPECT_NEAR(after.x, 1.0, 1e-9);
  EXPECT_NEAR(after.y, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(tw.v, 0.3);
  const Pose2D f0 = s.odometry(20.0, Pose2D{4.0, 2.0, 0.6}, tw);
  Twist2D tw2{0.3, 0.1};
  const Pose2D f1 = s.odometry(22.0, Pose2D{5.0, 2.5, 0.9}, tw2);  // moved, frozen
  EXPECT_DOUBLE_EQ(f1.x, f0.x);
  EXPECT_DOUBLE_EQ(f1.theta, f0.theta);
  EXPECT_EQ(tw2.v, 0.0);
  Twist2D tw3{0.3, 0.1};
  const Pose2D thawed = s.odometry(23.5, Pose2D{5.0, 2.5, 0.9}, tw3);
  EXPECT_GT(std::hypot(thawed.x - f0.x, thawed.y - f0.y), 0.5);  // caught up with the wheels
  EXPECT_EQ(tw3.v, 0.3);
}

TEST(DelayLine, ReleasesInTimeOrderWhenDue) {
  DelayLine<int> d;
  d.push(1.0, 1);
  d.push(0.5, 0);
  d.push(1.0, 2);
  d.push(3.0, 3);
  EXPECT_TRUE(d.due(0.4).empty());
  EXPECT_EQ(d.due(1.0), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(d.size(), 1u);
  EXPECT_EQ(d.due(10.0), (std::vector<int>{3}));
}

// test/data/fault_texts.txt: the texts the Python parser reads too, and what both must say
TEST(Faults, TheSharedTextsAsTheFileSays) {
  std::ifstream in(std::string(VS_NAV_SIM_DIR) + "/test/data/fault_texts.txt");
  ASSERT_TRUE(in.good());
  std::string line;
  int cases = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string text, expect;
    words >> text >> expect;
    bool accepted = true;
    try {
      parseFault(text);
    } catch (const std::invalid_argument&) {
      accepted = false;
    }
    EXPECT_EQ(accepted, expect == "accepted") << text << " (" << expect << ")";
    ++cases;
  }
  EXPECT_GT(cases, 40);
}
