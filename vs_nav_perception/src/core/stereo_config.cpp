// config/stereo_odometry.yaml for the offline tools: the nodelet's keys (forEachParameter)
// read with yaml-cpp.
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "vs_nav_perception/stereo_pipeline.h"

namespace vs_nav_perception {
namespace {

/// key "a/b" -> its scalar, for every scalar of the tree
void flatten(const YAML::Node& n, const std::string& prefix, std::map<std::string, YAML::Node>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) flatten(kv.second, prefix.empty() ? kv.first.as<std::string>() : prefix + "/" + kv.first.as<std::string>(), out);
  } else {
    out[prefix] = n;
  }
}

// the nodelet's wiring, not the odometry's
const std::set<std::string> kWiring{"odom_frame", "base_frame", "publish_tf", "max_pair_offset", "bridge_odom_topic",
                                    "heading_odom_topic"};

}  // namespace

std::string loadStereoConfig(const std::string& yaml_file, StereoPipelineParams& p) {
  std::map<std::string, YAML::Node> values;
  try {
    flatten(YAML::LoadFile(yaml_file), "", values);
  } catch (const YAML::Exception& e) {
    return yaml_file + ": " + e.what();
  }
  std::ostringstream err;
  std::set<std::string> used;
  forEachParameter(p, [&](const char* key, auto& value) {
    const auto it = values.find(key);
    if (it == values.end()) return;
    used.insert(key);
    try {
      value = it->second.as<std::decay_t<decltype(value)>>();
    } catch (const YAML::Exception&) {
      err << yaml_file << ": " << key << " has the wrong type; ";
    }
  });
  for (const auto& kv : values)
    if (!used.count(kv.first) && !kWiring.count(kv.first)) err << yaml_file << ": unknown parameter " << kv.first << "; ";
  return err.str();
}

}  // namespace vs_nav_perception
