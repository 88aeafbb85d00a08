// config/stereo_odometry.yaml for the offline tools, through the nodelet's table.
#include <set>
#include <string>

#include "vs_nav_common/yaml_parameters.h"
#include "vs_nav_perception/stereo_pipeline.h"

namespace vs_nav_perception {

const std::set<std::string>& stereoNodeletKeys() {
  static const std::set<std::string> wiring{"odom_frame", "base_frame", "publish_tf", "max_pair_offset",
                                            "bridge_odom_topic", "heading_odom_topic"};
  return wiring;
}

std::string loadStereoConfig(const std::string& yaml_file, StereoPipelineParams& p) {
  return vs_nav_common::loadYamlParameters(yaml_file, p, stereoNodeletKeys());
}

}  // namespace vs_nav_perception
