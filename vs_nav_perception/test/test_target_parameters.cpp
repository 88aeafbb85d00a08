// The TargetTracker's parameters named once (target_parameters.h): config/target_tracker.yaml
// has every key of the table with the code's default, and no key the nodelet does not read.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <type_traits>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "vs_nav_perception/target_parameters.h"

using namespace vs_nav_perception;

namespace {
void flatten(const YAML::Node& n, const std::string& prefix, std::map<std::string, YAML::Node>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) flatten(kv.second, prefix.empty() ? kv.first.as<std::string>() : prefix + "/" + kv.first.as<std::string>(), out);
  } else {
    out[prefix] = n;
  }
}
// what the nodelet reads beside the table: its wiring and the choices given by name
const std::set<std::string> kNodeletOnly{"image_transport", "odom_topic", "base_frame", "max_odom_age", "camera_rectified",
                                         "estimation/plane_from", "estimation/method"};
}  // namespace

TEST(TargetParameters, TheShippedYamlIsTheCodesDefaultsKeyForKey) {
  std::map<std::string, YAML::Node> yaml;
  flatten(YAML::LoadFile(std::string(VS_NAV_PERCEPTION_CONFIG) + "/target_tracker.yaml"), "", yaml);
  TargetParams defaults;
  std::set<std::string> table;
  forEachParameter(defaults, [&](const char* key, auto& value) {
    table.insert(key);
    const auto it = yaml.find(key);
    ASSERT_NE(it, yaml.end()) << key << " is read by the nodelet but not in target_tracker.yaml";
    using T = std::decay_t<decltype(value)>;
    if constexpr (std::is_floating_point_v<T>)  // the yaml's decimals of an irrational default
      EXPECT_NEAR(it->second.as<T>(), value, 1e-9 * std::max(1.0, std::abs(value))) << key << ": the yaml and the code differ";
    else
      EXPECT_EQ(it->second.as<T>(), value) << key << ": the yaml and the code differ";
  });
  EXPECT_GE(table.size(), 30u);
  for (const auto& [key, node] : yaml)
    EXPECT_TRUE(table.count(key) || kNodeletOnly.count(key)) << key << " is in target_tracker.yaml but nothing reads it";
}
