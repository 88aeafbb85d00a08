// The simulator node's parameters (config/simulator.yaml, README "Parameters") into the
// core's SimConfig.
#pragma once

#include "vs_nav_common/ros/param_reader.h"
#include "vs_nav_sim/simulation.h"

namespace vs_nav_sim {

/// Every sensor's, the base's and the odometry's parameters; problems collect in `p.errors()`.
SimConfig readConfig(vs_nav_common::ParamReader& p);

}  // namespace vs_nav_sim
