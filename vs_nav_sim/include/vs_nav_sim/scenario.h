// A navigation scenario (vs_nav_sim/README.md, "Scenarios"): a world, a start and a goal
// pose, and how the scenario benchmark runs and randomizes it. No ROS.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vs_nav_sim/types.h"
#include "vs_nav_sim/world.h"

namespace vs_nav_sim {

struct ObstacleJitter {
  int index = 0;
  double dx = 0.0, dy = 0.0;  ///< m, uniform in [-d, d]
};

enum class WaypointMode { Stop, Pass };

/// A waypoint of a route scenario (`route:`): where its reference is rendered, and whether
/// the robot stops there or passes on to the next one.
struct Waypoint {
  Pose2D pose;  ///< map; the file gives yaw in degrees
  WaypointMode mode = WaypointMode::Stop;
  double switch_distance = 0.0;  ///< m, pass only: switch to the next waypoint within it (0: the navigator's)
};

struct Scenario {
  std::string file;        ///< absolute path of the scenario file
  std::string world_file;  ///< absolute
  Pose2D start;            ///< map; the file gives yaw in degrees
  Pose2D goal;             ///< map; the reference image is rendered here (a route's: its last waypoint)
  std::vector<Waypoint> route;  ///< `route:` instead of `goal:`; empty for a single goal
  /// the poster's printed [width, height] (m) the goal gives (for the estimation); nothing
  /// when the scenario is silent or says `unknown` (then `poster_size_unknown`)
  std::optional<std::pair<double, double>> poster_size;
  bool poster_size_unknown = false;  ///< `poster_size: unknown`: the runner must not take it from the world
  int runs = 10;
  double timeout_s = 180.0;  ///< sim time
  double start_dx = 0.0, start_dy = 0.0, start_dyaw = 0.0;  ///< randomize.start (m, m, rad)
  std::vector<ObstacleJitter> obstacles;                    ///< randomize.obstacles
};

/// Reads and validates a scenario file: unknown keys are errors, `world` is relative to the
/// scenario file, exactly one of `goal` and `route`, a route ends with a stop waypoint.
/// Throws WorldError naming the file and the field (and a waypoint by its index).
Scenario loadScenario(const std::string& path);
/// The same from the file's text; `path` names it in errors and places a relative `world`.
Scenario parseScenario(const std::string& yaml_text, const std::string& path);

/// The poses to reach in order: the route's, or the goal alone.
std::vector<Pose2D> scenarioGoals(const Scenario& s);

/// The scenario's world with the robot at the scenario's start.
World scenarioWorld(const Scenario& s);

}  // namespace vs_nav_sim
