// The algebra of planar poses (SE(2)) as the obstacle and control cores name it: the one in
// vs_nav_common/pose2d.h. No ROS.
#pragma once

#include "vs_nav_common/pose2d.h"
#include "vs_nav_obstacles/types.h"

namespace vs_nav_obstacles {

using vs_nav_common::between;
using vs_nav_common::compose;
using vs_nav_common::interpolate;
using vs_nav_common::inverse;
using vs_nav_common::transformPoint;

}  // namespace vs_nav_obstacles
