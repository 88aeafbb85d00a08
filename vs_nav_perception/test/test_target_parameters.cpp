// The TargetTracker's parameters named once (target_parameters.h): config/target_tracker.yaml
// has every key of the table with the code's default, and no key the nodelet does not read.
#include <string>

#include <gtest/gtest.h>

#include "vs_nav_common/yaml_parameters.h"
#include "vs_nav_perception/target_parameters.h"

TEST(TargetParameters, TheShippedYamlIsTheCodesDefaultsKeyForKey) {
  // what the nodelet reads beside the table: its wiring and the choices given by name
  const std::set<std::string> nodelet_only{"image_transport", "odom_topic", "base_frame", "max_odom_age",
                                           "camera_rectified", "estimation/plane_from", "estimation/method"};
  EXPECT_EQ(vs_nav_common::yamlDiffersFromDefaults<vs_nav_perception::TargetParams>(
                std::string(VS_NAV_PERCEPTION_CONFIG) + "/target_tracker.yaml", nodelet_only),
            "");
}
