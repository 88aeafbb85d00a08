// The world for rviz: walls, obstacles, posters and the robot's footprint as markers in map.
#pragma once

#include <visualization_msgs/MarkerArray.h>

#include "vs_nav_sim/world.h"

namespace vs_nav_sim {

visualization_msgs::MarkerArray worldMarkers(const World& w);

}  // namespace vs_nav_sim
