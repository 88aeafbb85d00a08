#include "vs_nav_sim/world.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

namespace vs_nav_sim {
namespace {

namespace fs = std::filesystem;

/// Carries the file name and the path of the field being read, for error messages.
class Ctx {
 public:
  Ctx(std::string origin, std::string base_dir) : origin_(std::move(origin)), base_(std::move(base_dir)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    std::ostringstream os;
    os << origin_ << ": " << (field.empty() ? "(top level)" : field) << ": " << what;
    throw WorldError(os.str());
  }

  std::string resolve(const std::string& p) const {
    if (p.empty() || fs::path(p).is_absolute()) return p;
    return (fs::path(base_) / p).lexically_normal().string();
  }

 private:
  std::string origin_, base_;
};

std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }
std::string idx(const std::string& a, std::size_t i) { return a + "[" + std::to_string(i) + "]"; }

void checkKeys(const Ctx& c, const YAML::Node& n, const std::string& field, const std::set<std::string>& allowed) {
  if (!n.IsMap()) c.fail(field, "must be a mapping");
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) c.fail(field, "a key must be text");
    const auto key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      c.fail(join(field, key), "unknown key (allowed: " + list + ")");
    }
  }
}

double num(const Ctx& c, const YAML::Node& n, const std::string& field) {
  if (!n || !n.IsScalar()) c.fail(field, "must be a number");
  double v;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    c.fail(field, "must be a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) c.fail(field, "must be finite");
  return v;
}

double required(const Ctx& c, const YAML::Node& parent, const std::string& key, const std::string& field) {
  if (!parent[key]) c.fail(join(field, key), "missing");
  return num(c, parent[key], join(field, key));
}

double optional(const Ctx& c, const YAML::Node& parent, const std::string& key, const std::string& field, double def) {
  if (!parent[key]) return def;
  return num(c, parent[key], join(field, key));
}

double positive(const Ctx& c, double v, const std::string& field) {
  if (!(v > 0.0)) c.fail(field, "must be > 0, got " + std::to_string(v));
  return v;
}

std::vector<double> vec(const Ctx& c, const YAML::Node& n, const std::string& field, std::size_t size) {
  if (!n) c.fail(field, "missing");
  if (!n.IsSequence() || n.size() != size)
    c.fail(field, "must be a list of " + std::to_string(size) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < size; ++i) out.push_back(num(c, n[i], idx(field, i)));
  return out;
}

Color color(const Ctx& c, const YAML::Node& parent, const std::string& field, Color def) {
  if (!parent["color"]) return def;
  const auto v = vec(c, parent["color"], join(field, "color"), 3);
  for (std::size_t i = 0; i < 3; ++i)
    if (v[i] < 0.0 || v[i] > 1.0) c.fail(idx(join(field, "color"), i), "must be in [0, 1]");
  return {v[0], v[1], v[2]};
}

cv::Mat readImage(const Ctx& c, const std::string& path, const std::string& field) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) c.fail(field, "image '" + path + "' does not exist");
  cv::Mat im = cv::imread(path, cv::IMREAD_COLOR);
  if (im.empty()) c.fail(field, "image '" + path + "' cannot be read as an image");
  if (im.cols < 8 || im.rows < 8) c.fail(field, "image '" + path + "' is too small (< 8 px)");
  return im;
}

Surface surface(const Ctx& c, const YAML::Node& n, const std::string& field, Color def) {
  Surface s;
  s.color = color(c, n, field, def);
  if (n["texture"]) {
    if (!n["texture"].IsScalar()) c.fail(join(field, "texture"), "must be 'noise' or an image path");
    s.texture = n["texture"].as<std::string>();
    if (s.texture != "noise" && !s.texture.empty()) {
      s.texture = c.resolve(s.texture);
      s.texture_image = readImage(c, s.texture, join(field, "texture"));
    }
  }
  s.texture_size = positive(c, optional(c, n, "texture_size", field, 1.0), join(field, "texture_size"));
  return s;
}

Pose2D pose(const Ctx& c, const YAML::Node& n, const std::string& field) {
  const auto v = vec(c, n, field, 3);
  return {v[0], v[1], wrapAngle(deg2rad(v[2]))};
}

/// The world from its parsed document (parseWorld's, inside its YAML exception guard).
World parseRoot(const Ctx& c, const YAML::Node& root) {
  if (!root || root.IsNull()) c.fail("", "file is empty");
  checkKeys(c, root, "", {"name", "seed", "walls", "posters", "obstacles", "robot", "floor", "background"});

  World w;
  if (!root["name"] || !root["name"].IsScalar() || root["name"].Scalar().empty()) c.fail("name", "missing");
  w.name = root["name"].as<std::string>();
  if (root["seed"]) {
    const double s = num(c, root["seed"], "seed");
    // beyond 2^53 a double holds no exact integer, and a cast out of range is undefined
    if (!(s >= 0 && s <= 9007199254740992.0) || s != std::floor(s))
      c.fail("seed", "must be a non-negative integer (at most 2^53)");
    w.seed = static_cast<std::uint64_t>(s);
  }

  auto list = [&](const char* key) {
    const YAML::Node n = root[key];
    if (n && !n.IsSequence() && !n.IsNull()) c.fail(key, "must be a list");
    return n;
  };

  if (const auto walls = list("walls")) {
    for (std::size_t i = 0; i < walls.size(); ++i) {
      const auto f = idx("walls", i);
      const auto& n = walls[i];
      checkKeys(c, n, f, {"from", "to", "height", "thickness", "color", "texture", "texture_size"});
      Wall wall;
      const auto a = vec(c, n["from"], join(f, "from"), 2);
      const auto b = vec(c, n["to"], join(f, "to"), 2);
      wall.from = {a[0], a[1]};
      wall.to = {b[0], b[1]};
      if ((wall.to - wall.from).norm() < 1e-3) c.fail(f, "from and to are the same point");
      wall.height = positive(c, optional(c, n, "height", f, 2.5), join(f, "height"));
      wall.thickness = positive(c, optional(c, n, "thickness", f, 0.1), join(f, "thickness"));
      wall.surface = surface(c, n, f, Color{0.85, 0.84, 0.80});
      w.walls.push_back(std::move(wall));
    }
  }

  if (const auto posters = list("posters")) {
    for (std::size_t i = 0; i < posters.size(); ++i) {
      const auto f = idx("posters", i);
      const auto& n = posters[i];
      checkKeys(c, n, f, {"image", "center", "yaw_deg", "width", "height"});
      Poster p;
      if (!n["image"] || !n["image"].IsScalar()) c.fail(join(f, "image"), "missing");
      p.image = c.resolve(n["image"].as<std::string>());
      p.image_bgr = readImage(c, p.image, join(f, "image"));
      const auto ctr = vec(c, n["center"], join(f, "center"), 3);
      p.center = {ctr[0], ctr[1], ctr[2]};
      p.yaw = wrapAngle(deg2rad(required(c, n, "yaw_deg", f)));
      p.width = positive(c, required(c, n, "width", f), join(f, "width"));
      p.height = positive(c, required(c, n, "height", f), join(f, "height"));
      if (p.center.z() - p.height / 2 < 0.0) c.fail(join(f, "center"), "poster reaches below the floor");
      w.posters.push_back(std::move(p));
    }
  }

  if (const auto obstacles = list("obstacles")) {
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const auto f = idx("obstacles", i);
      const auto& n = obstacles[i];
      if (!n.IsMap()) c.fail(f, "must be a mapping");
      if (!n["type"] || !n["type"].IsScalar()) c.fail(join(f, "type"), "missing (box or cylinder)");
      const auto type = n["type"].as<std::string>();
      Obstacle o;
      const auto ctr = vec(c, n["center"], join(f, "center"), 2);
      o.center = {ctr[0], ctr[1]};
      if (type == "box") {
        checkKeys(c, n, f, {"type", "center", "size", "yaw_deg", "color"});
        o.type = ObstacleType::Box;
        const auto s = vec(c, n["size"], join(f, "size"), 3);
        for (std::size_t k = 0; k < 3; ++k) positive(c, s[k], idx(join(f, "size"), k));
        o.size = {s[0], s[1], s[2]};
        o.yaw = wrapAngle(deg2rad(optional(c, n, "yaw_deg", f, 0.0)));
      } else if (type == "cylinder") {
        checkKeys(c, n, f, {"type", "center", "radius", "height", "color"});
        o.type = ObstacleType::Cylinder;
        o.radius = positive(c, required(c, n, "radius", f), join(f, "radius"));
        o.height = positive(c, required(c, n, "height", f), join(f, "height"));
      } else {
        c.fail(join(f, "type"), "unknown obstacle type '" + type + "' (box or cylinder)");
      }
      o.color = color(c, n, f, o.color);
      w.obstacles.push_back(o);
    }
  }

  if (!root["robot"]) c.fail("robot", "missing");
  checkKeys(c, root["robot"], "robot", {"start", "radius", "height"});
  w.robot.start = pose(c, root["robot"]["start"], "robot.start");
  w.robot.radius = positive(c, optional(c, root["robot"], "radius", "robot", 0.25), "robot.radius");
  w.robot.height = positive(c, optional(c, root["robot"], "height", "robot", 1.0), "robot.height");

  if (root["floor"]) {
    checkKeys(c, root["floor"], "floor", {"color", "texture", "texture_size"});
    w.floor = surface(c, root["floor"], "floor", Color{0.55, 0.52, 0.48});
  } else {
    w.floor.color = Color{0.55, 0.52, 0.48};
  }
  if (root["background"]) {
    YAML::Node holder;
    holder["color"] = root["background"];
    w.background = color(c, holder, "background", w.background);
  }
  return w;
}

}  // namespace

World parseWorld(const std::string& yaml_text, const std::string& origin, const std::string& base_dir) {
  const Ctx c(origin, base_dir);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    c.fail("", std::string("YAML does not parse: ") + e.what());
  }
  // a document yaml-cpp reads but that is no world (a key that is a list, a scalar asked
  // for as a map, ...) throws from yaml-cpp: refused like any bad field
  try {
    return parseRoot(c, root);
  } catch (const YAML::Exception& e) {
    c.fail("", std::string("not a world file: ") + e.what());
  }
}

World loadWorld(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw WorldError(path + ": cannot open the world file");
  std::stringstream ss;
  ss << in.rdbuf();
  const auto base = fs::absolute(fs::path(path)).parent_path().string();
  World w = parseWorld(ss.str(), path, base);
  w.file = fs::absolute(fs::path(path)).lexically_normal().string();
  return w;
}

}  // namespace vs_nav_sim
