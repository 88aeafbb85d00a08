#include "vs_nav_sim/scenario.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <set>

#include <yaml-cpp/yaml.h>

namespace vs_nav_sim {
namespace fs = std::filesystem;

namespace {

Pose2D pose3(const YAML::Node& n, const std::string& where) {
  if (!n || !n.IsSequence() || n.size() != 3) throw WorldError(where + ": must be [x, y, yaw_deg]");
  Pose2D p{n[0].as<double>(), n[1].as<double>(), n[2].as<double>() * M_PI / 180.0};
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) throw WorldError(where + ": not finite");
  return p;
}

double nonNegative(const YAML::Node& n, const char* key, const std::string& where) {
  if (!n[key]) return 0.0;
  const double v = n[key].as<double>();
  if (!(v >= 0) || !std::isfinite(v)) throw WorldError(where + "." + key + ": must be a finite number >= 0");
  return v;
}

/// One waypoint of `route:`: [x, y, yaw_deg] (a stop) or {pose, mode, switch_distance}.
Waypoint waypoint(const YAML::Node& n, const std::string& where) {
  Waypoint w;
  if (n.IsSequence()) {
    w.pose = pose3(n, where);
    return w;
  }
  if (!n.IsMap()) throw WorldError(where + ": must be [x, y, yaw_deg] or {pose: [x, y, yaw_deg], mode, switch_distance}");
  for (const auto& kv : n) {
    const auto k = kv.first.as<std::string>();
    if (k != "pose" && k != "mode" && k != "switch_distance") throw WorldError(where + ": unknown key '" + k + "'");
  }
  if (!n["pose"]) throw WorldError(where + ".pose: missing");
  w.pose = pose3(n["pose"], where + ".pose");
  if (const auto m = n["mode"]) {
    const std::string mode = m.IsScalar() ? m.as<std::string>() : "";
    if (mode == "stop") w.mode = WaypointMode::Stop;
    else if (mode == "pass") w.mode = WaypointMode::Pass;
    else throw WorldError(where + ".mode: must be stop or pass (got '" + mode + "')");
  }
  if (const auto d = n["switch_distance"]) {
    if (w.mode != WaypointMode::Pass) throw WorldError(where + ".switch_distance: only a pass waypoint has one");
    try {
      w.switch_distance = d.as<double>();
    } catch (const YAML::Exception&) {
      throw WorldError(where + ".switch_distance: must be a number (m)");
    }
    if (!(w.switch_distance >= 0) || !std::isfinite(w.switch_distance))
      throw WorldError(where + ".switch_distance: must be a finite number >= 0 m");
  }
  return w;
}

void onlyKeys(const YAML::Node& n, const std::set<std::string>& keys, const std::string& where) {
  for (const auto& kv : n) {
    const auto k = kv.first.as<std::string>();
    if (!keys.count(k)) throw WorldError(where + ": unknown key '" + k + "'");
  }
}

}  // namespace

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw WorldError(path + ": cannot open the scenario file");
  std::stringstream text;
  text << in.rdbuf();
  return parseScenario(text.str(), path);
}

Scenario parseScenario(const std::string& yaml_text, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw WorldError(path + ": " + e.what());
  }
  if (!root.IsMap()) throw WorldError(path + ": a scenario is a YAML mapping");
  Scenario s;
  s.file = fs::absolute(path).lexically_normal().string();
  try {
    onlyKeys(root,
             {"name", "description", "world", "start", "goal", "route", "poster_size", "runs", "timeout_s", "randomize",
              "faults", "expect_stop_within_s"},
             path);
    if (!root["world"]) throw WorldError(path + ": 'world' is required");
    fs::path w(root["world"].as<std::string>());
    if (w.is_relative()) w = fs::path(s.file).parent_path() / w;
    s.world_file = w.lexically_normal().string();
    s.start = pose3(root["start"], path + ": start");
    if (root["goal"] && root["route"]) throw WorldError(path + ": give either 'goal' or 'route', not both");
    if (!root["goal"] && !root["route"]) throw WorldError(path + ": 'goal' or 'route' is required");
    if (const auto r = root["route"]) {
      if (!r.IsSequence() || r.size() == 0) throw WorldError(path + ": route: must be a list of at least one waypoint");
      for (std::size_t i = 0; i < r.size(); ++i)
        s.route.push_back(waypoint(r[i], path + ": route[" + std::to_string(i) + "]"));
      if (s.route.back().mode != WaypointMode::Stop)
        throw WorldError(path + ": route[" + std::to_string(s.route.size() - 1) +
                         "].mode: the last waypoint must be a stop (a route ends stopping)");
      s.goal = s.route.back().pose;
    } else {
      s.goal = pose3(root["goal"], path + ": goal");
    }
    if (const auto ps = root["poster_size"]) {
      if (ps.IsScalar() && ps.as<std::string>() == "unknown") {
        s.poster_size_unknown = true;
      } else {
        if (!ps.IsSequence() || ps.size() != 2) throw WorldError(path + ": poster_size: must be [width, height] in m or 'unknown'");
        const double w = ps[0].as<double>(), h = ps[1].as<double>();
        if (!(w > 0) || !(h > 0) || !std::isfinite(w) || !std::isfinite(h))
          throw WorldError(path + ": poster_size: width and height must be > 0 m");
        s.poster_size = std::make_pair(w, h);
      }
    }
    if (root["runs"]) s.runs = root["runs"].as<int>();
    if (s.runs < 1) throw WorldError(path + ": runs must be >= 1");
    if (root["timeout_s"]) s.timeout_s = root["timeout_s"].as<double>();
    if (!(s.timeout_s > 0)) throw WorldError(path + ": timeout_s must be > 0");
    if (const auto r = root["randomize"]) {
      onlyKeys(r, {"start", "obstacles"}, path + ": randomize");
      if (const auto st = r["start"]) {
        onlyKeys(st, {"dx", "dy", "dyaw_deg"}, path + ": randomize.start");
        s.start_dx = nonNegative(st, "dx", path + ": randomize.start");
        s.start_dy = nonNegative(st, "dy", path + ": randomize.start");
        s.start_dyaw = nonNegative(st, "dyaw_deg", path + ": randomize.start") * M_PI / 180.0;
      }
      if (const auto obs = r["obstacles"]) {
        for (std::size_t i = 0; i < obs.size(); ++i) {
          const std::string where = path + ": randomize.obstacles[" + std::to_string(i) + "]";
          onlyKeys(obs[i], {"index", "dx", "dy"}, where);
          ObstacleJitter j;
          j.index = obs[i]["index"].as<int>();
          j.dx = nonNegative(obs[i], "dx", where);
          j.dy = nonNegative(obs[i], "dy", where);
          s.obstacles.push_back(j);
        }
      }
    }
  } catch (const YAML::Exception& e) {
    throw WorldError(path + ": " + e.what());
  }
  return s;
}

std::vector<Pose2D> scenarioGoals(const Scenario& s) {
  if (s.route.empty()) return {s.goal};
  std::vector<Pose2D> out;
  for (const auto& w : s.route) out.push_back(w.pose);
  return out;
}

World scenarioWorld(const Scenario& s) {
  World w = loadWorld(s.world_file);
  for (const auto& j : s.obstacles)
    if (j.index < 0 || j.index >= static_cast<int>(w.obstacles.size()))
      throw WorldError(s.file + ": randomize.obstacles: index " + std::to_string(j.index) + " but the world has " +
                       std::to_string(w.obstacles.size()) + " obstacles");
  w.robot.start = s.start;
  return w;
}

}  // namespace vs_nav_sim
