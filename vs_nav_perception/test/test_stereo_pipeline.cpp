// The stereo odometry as the nodelet and the offline tool run it (stereo_pipeline.h): the
// shipped yaml is the code's defaults, key for key; a bad yaml is refused naming what is
// wrong; an untrusted pair is bridged by the wheel poses given; nothing runs before start.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <string>

#include "vs_nav_common/yaml_parameters.h"
#include "vs_nav_perception/stereo_pipeline.h"
#include "stereo_fixtures.h"

using namespace vs_nav_perception;
using namespace vs_nav_perception::test;

namespace {
std::string writeTemp(const std::string& text) {
  const std::string path = testing::TempDir() + "stereo_config_test.yaml";
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST(StereoPipeline, TheShippedYamlIsTheCodesDefaultsKeyForKey) {
  EXPECT_EQ(vs_nav_common::yamlDiffersFromDefaults<StereoPipelineParams>(
                std::string(VS_NAV_PERCEPTION_CONFIG) + "/stereo_odometry.yaml", stereoNodeletKeys()),
            "");
  int keys = 0;
  StereoPipelineParams p;
  forEachParameter(p, [&](const char*, auto&) { ++keys; });
  EXPECT_GE(keys, 40);
}

TEST(StereoPipeline, ABadYamlIsRefusedNamingWhatIsWrong) {
  StereoPipelineParams p;
  const std::string why =
      loadStereoConfig(writeTemp("features:\n  per_bucket: many\n  colour: red\nheading_gain: 0.5\nodom_frame: x\n"), p);
  EXPECT_NE(why.find("features/per_bucket has the wrong type"), std::string::npos) << why;
  EXPECT_NE(why.find("unknown parameter features/colour"), std::string::npos) << why;
  EXPECT_EQ(why.find("odom_frame"), std::string::npos) << why;  // the nodelet's wiring: accepted
  EXPECT_DOUBLE_EQ(p.trajectory.heading_gain, 0.5);
  EXPECT_NE(loadStereoConfig("/nonexistent.yaml", p).find("/nonexistent.yaml"), std::string::npos);
  p.trajectory.heading_gain = 2.0;
  p.vo.min_inliers = 0;
  try {
    StereoOdometryPipeline bad(p);
    FAIL() << "bad parameters accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("heading_gain"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("min_inliers"), std::string::npos) << e.what();
  }
}

TEST(StereoPipeline, AnUntrustedPairIsBridgedByTheWheelPosesGiven) {
  StereoRig rig;
  StereoOdometryPipeline pipeline{StereoPipelineParams{}};
  cv::Mat l, r;
  rig.render(1.0, 0.5, 0.0, l, r);
  EXPECT_THROW(pipeline.process(l, r, 0.0), std::logic_error);
  pipeline.start(simCamera(), rig.mount());
  Pose3 wheel = Pose3::Identity();
  pipeline.addWheelPose(0.0, wheel);
  EXPECT_TRUE(pipeline.process(l, r, 0.0).frame.trusted);
  // the camera freezes while the wheels say 5 cm forwards
  wheel.translation().x() = 0.05;
  pipeline.addWheelPose(0.1, wheel);
  const auto out = pipeline.process(l, r, 0.1);
  EXPECT_FALSE(out.frame.trusted);
  EXPECT_TRUE(out.state.bridged) << out.state.reason;
  EXPECT_NEAR(out.state.T_odom_base.translation().x(), 0.05, 0.01);
  // refused input changes nothing
  const auto refused = pipeline.process(cv::Mat(), r, 0.2);
  EXPECT_TRUE(refused.frame.refused);
  EXPECT_TRUE(refused.state.T_odom_base.isApprox(out.state.T_odom_base));
}
