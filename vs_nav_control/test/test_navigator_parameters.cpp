// The navigator's parameters named once (navigator_parameters.h): config/navigator.yaml has
// every key of the table with the code's default, and no key the nodelet does not read.
#include <string>

#include <gtest/gtest.h>

#include "vs_nav_common/yaml_parameters.h"
#include "vs_nav_control/navigator_parameters.h"

TEST(NavigatorParameters, TheShippedYamlIsTheCodesDefaultsKeyForKey) {
  // what the nodelet reads beside the table: its wiring and the choices given by name
  const std::set<std::string> nodelet_only{"rate", "wait_for_goal", "reference_timeout", "odom_topic", "odom_frame",
                                           "base_frame", "camera/from_tf", "camera/max_misalignment", "servo/law",
                                           "positioning/scheme", "avoidance/method", "avoidance/switching",
                                           "route/switch_distance"};
  EXPECT_EQ(vs_nav_common::yamlDiffersFromDefaults<vs_nav_control::NavigatorParams>(
                std::string(VS_NAV_CONTROL_CONFIG) + "/navigator.yaml", nodelet_only),
            "");
  int keys = 0;
  vs_nav_control::NavigatorParams p;
  forEachParameter(p, [&](const char*, auto&) { ++keys; });
  EXPECT_GE(keys, 90);
}
