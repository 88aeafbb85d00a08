#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "vs_nav_sim/geometry.h"
#include "vs_nav_sim/scenario.h"
#include "vs_nav_sim/world.h"

using namespace vs_nav_sim;
namespace fs = std::filesystem;

namespace {

const std::string kWorlds = std::string(VS_NAV_SIM_DIR) + "/worlds";

std::string errorOf(const std::string& yaml) {
  try {
    parseWorld(yaml, "bad.yaml", kWorlds);
  } catch (const WorldError& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal = R"(
name: minimal
robot: {start: [0, 0, 90]}
)";

}  // namespace

TEST(World, ShippedWorldsLoadAndBuild) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(kWorlds)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const World w = loadWorld(entry.path().string());
    EXPECT_FALSE(w.name.empty());
    EXPECT_FALSE(w.walls.empty());
    EXPECT_FALSE(w.posters.empty());
    for (const auto& p : w.posters) EXPECT_FALSE(p.image_bgr.empty());
    const SceneGeometry g = buildGeometry(w);
    EXPECT_GT(g.triangles.size(), 12u * w.walls.size());
    ++n;
  }
  EXPECT_GE(n, 3);
}

TEST(World, ThesisWorldHasTheThesisPoster) {
  const World w = loadWorld(kWorlds + "/thesis_experiment.yaml");
  ASSERT_EQ(w.posters.size(), 1u);
  EXPECT_DOUBLE_EQ(w.posters[0].width, 0.558);
  EXPECT_DOUBLE_EQ(w.posters[0].height, 0.735);
  EXPECT_NEAR(w.posters[0].yaw, M_PI, 1e-12);
  EXPECT_GE(w.obstacles.size(), 1u);
  EXPECT_EQ(w.seed, 7u);
}

TEST(World, MinimalDefaults) {
  const World w = parseWorld(kMinimal, "min.yaml", kWorlds);
  EXPECT_EQ(w.name, "minimal");
  EXPECT_EQ(w.seed, 0u);
  EXPECT_TRUE(w.walls.empty());
  EXPECT_NEAR(w.robot.start.theta, M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(w.robot.radius, 0.25);
}

TEST(World, RelativePathsAreRelativeToTheFile) {
  const auto dir = fs::temp_directory_path() / "vs_nav_world_test";
  fs::create_directories(dir / "sub");
  fs::copy_file(kWorlds + "/posters/starry_night_portrait.jpg", dir / "sub" / "p.jpg", fs::copy_options::overwrite_existing);
  std::ofstream(dir / "w.yaml") << "name: rel\nrobot: {start: [0,0,0]}\n"
                                   "posters: [{image: sub/p.jpg, center: [1,0,1], yaw_deg: 180, width: 0.5, height: 0.6}]\n";
  const World w = loadWorld((dir / "w.yaml").string());
  EXPECT_EQ(fs::path(w.posters[0].image), (dir / "sub" / "p.jpg").lexically_normal());
  fs::remove_all(dir);
}

struct BadCase {
  const char* yaml;
  const char* field;  // must appear in the message
};

class BadWorld : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadWorld, NamesFileAndField) {
  const auto msg = errorOf(GetParam().yaml);
  ASSERT_FALSE(msg.empty()) << "accepted: " << GetParam().yaml;
  EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find(GetParam().field), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadWorld,
    ::testing::Values(
        BadCase{"name: x\nrobot: {start: [0, 0, 0]\n", "YAML does not parse"},
        BadCase{"", "empty"},
        BadCase{"robot: {start: [0,0,0]}", "name"},
        BadCase{"name: x", "robot"},
        BadCase{"name: x\nrobot: {start: [0, 0]}", "robot.start"},
        BadCase{"name: x\nrobot: {start: [0, 0, a]}", "robot.start[2]"},
        BadCase{"name: x\nrobot: {start: [0,0,0], radius: -0.1}", "robot.radius"},
        BadCase{"name: x\nrobot: {start: [0,0,0]}\nwals: []", "wals"},
        BadCase{"name: x\nrobot: {start: [0,0,0]}\nwalls: [{from: [0,0], to: [0,0]}]", "walls[0]"},
        BadCase{"name: x\nrobot: {start: [0,0,0]}\nwalls: [{from: [0,0], to: [1,0], height: 0}]", "walls[0].height"},
        BadCase{"name: x\nrobot: {start: [0,0,0]}\nwalls: [{from: [0,0], to: [1,0], color: [1,2,0]}]", "walls[0].color[1]"},
        BadCase{"name: x\nrobot: {start: [0,0,0]}\nobstacles: [{type: box, center: [1,0], size: [1,-1,1]}]", "obstacles[0].size[1]"},
        BadCase{"name: x\nrobot: {start: [0,0,0]}\nobstacles: [{type: cone, center: [1,0]}]", "obstacles[0].type"},
        BadCase{"name: x\nrobot: {start: [0,0,0]}\nobstacles: [{type: cylinder, center: [1,0], height: 1}]", "obstacles[0].radius"},
        BadCase{"name: x\nrobot: {start: [0,0,0]}\nobstacles: [{type: box, center: [1,0], size: [1,1,1], radius: 2}]", "obstacles[0].radius"},
        BadCase{"name: x\nrobot: {start: [0,0,0]}\nposters: [{image: nope.png, center: [1,0,1], yaw_deg: 0, width: 1, height: 1}]", "posters[0].image"},
        BadCase{"name: x\nrobot: {start: [0,0,0]}\nposters: [{image: posters/SOURCES.md, center: [1,0,1], yaw_deg: 0, width: 1, height: 1}]", "cannot be read"},
        BadCase{"name: x\nrobot: {start: [0,0,0]}\nposters: [{image: posters/starry_night_portrait.jpg, center: [1,0,1], width: 1, height: 1}]", "posters[0].yaw_deg"},
        BadCase{"name: x\nseed: -3\nrobot: {start: [0,0,0]}", "seed"},
        BadCase{"name: x\nseed: 1e300\nrobot: {start: [0,0,0]}", "seed"},  // a cast out of range: undefined
        BadCase{"name: x\n? [1, 2]\n: 3\nrobot: {start: [0,0,0]}", "a key must be text"},
        BadCase{"name: x\nrobot: {start: {a: 1}}", "robot.start"},
        BadCase{"name: x\nrobot: {start: [0,0,.nan]}", "robot.start[2]"}));

TEST(World, MissingFile) {
  try {
    loadWorld("/nonexistent/world.yaml");
    FAIL();
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/world.yaml"), std::string::npos);
  }
}

TEST(Geometry, CylinderFacetsMeetTolerance) {
  for (double r : {0.05, 0.2, 0.5, 2.0}) {
    const int n = cylinderFacets(r, 2e-4);
    EXPECT_LE(r * (1 - std::cos(M_PI / n)), 2e-4 + 1e-12) << r;
  }
}

TEST(Geometry, NoiseTextureIsDeterministicTileableAndTextured) {
  const cv::Mat a = noiseTexture(5, 128, Color{0.5, 0.5, 0.5}, 0.35);
  const cv::Mat b = noiseTexture(5, 128, Color{0.5, 0.5, 0.5}, 0.35);
  const cv::Mat c = noiseTexture(6, 128, Color{0.5, 0.5, 0.5}, 0.35);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);
  // seamless: the jump across the wrap is no larger than between neighbouring columns
  double wrap = cv::norm(a.col(0), a.col(127), cv::NORM_L1), inner = 0;
  for (int x = 0; x + 1 < 128; ++x) inner = std::max(inner, cv::norm(a.col(x), a.col(x + 1), cv::NORM_L1));
  EXPECT_LE(wrap, inner * 1.01);
  cv::Scalar mean, stddev;
  cv::meanStdDev(a, mean, stddev);
  EXPECT_GT(stddev[0], 8.0);  // enough texture for corners and stereo matching
}

TEST(Scenario, ShippedScenariosLoadWithTheirWorlds) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(VS_NAV_SIM_DIR) + "/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    const Scenario s = loadScenario(e.path().string());
    const World w = scenarioWorld(s);
    EXPECT_NEAR(w.robot.start.x, s.start.x, 1e-12);
    EXPECT_NEAR(w.robot.start.theta, s.start.theta, 1e-12);
    EXPECT_FALSE(w.posters.empty());
    EXPECT_GE(s.runs, 1);
    ++n;
  }
  EXPECT_GE(n, 10);
  const Scenario t = loadScenario(std::string(VS_NAV_SIM_DIR) + "/scenarios/thesis.yaml");
  EXPECT_NEAR(t.goal.x, 5.0, 1e-12);
  EXPECT_NEAR(t.start_dyaw, 8.0 * M_PI / 180.0, 1e-12);
  ASSERT_EQ(t.obstacles.size(), 1u);
}

TEST(Scenario, BadScenariosNameTheField) {
  const auto dir = std::filesystem::temp_directory_path() / "vsnav_scenario_test";
  std::filesystem::create_directories(dir);
  const std::string world = std::string(VS_NAV_SIM_DIR) + "/worlds/thesis_experiment.yaml";
  auto check = [&](const std::string& text, const std::string& expected) {
    const auto f = (dir / "s.yaml").string();
    std::ofstream(f) << text;
    try {
      scenarioWorld(loadScenario(f));
      ADD_FAILURE() << "accepted: " << text;
    } catch (const WorldError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  const std::string base = "world: " + world + "\nstart: [0, 0, 0]\ngoal: [5, 0, 0]\n";
  check(base + "rnus: 3\n", "unknown key 'rnus'");
  check("world: " + world + "\nstart: [0, 0]\ngoal: [5, 0, 0]\n", "start");
  check(base + "runs: 0\n", "runs");
  check(base + "randomize: {start: {dx: -1}}\n", "randomize.start.dx");
  check(base + "randomize: {obstacles: [{index: 7, dx: 0.1}]}\n", "index 7");
  check("start: [0, 0, 0]\ngoal: [5, 0, 0]\n", "'world' is required");
  check(base + "poster_size: [0.9]\n", "poster_size");
  check(base + "poster_size: [0.9, -1]\n", "poster_size");
  check(base + "poster_size: big\n", "poster_size");
  // routes
  const std::string head = "world: " + world + "\nstart: [0, 0, 0]\n";
  check(head, "'goal' or 'route' is required");
  check(base + "route: [[1, 0, 0]]\n", "either 'goal' or 'route', not both");
  check(head + "route: []\n", "route: must be a list of at least one waypoint");
  check(head + "route: [[1, 0]]\n", "route[0]: must be [x, y, yaw_deg]");
  check(head + "route: [[1, 0, 0], {pose: [2, 0, .nan]}]\n", "route[1].pose: not finite");
  check(head + "route: [{pose: [1, 0, 0], mode: hop}, [2, 0, 0]]\n", "route[0].mode: must be stop or pass (got 'hop')");
  check(head + "route: [{pose: [1, 0, 0], speed: 1}, [2, 0, 0]]\n", "route[0]: unknown key 'speed'");
  check(head + "route: [{mode: pass}, [2, 0, 0]]\n", "route[0].pose: missing");
  check(head + "route: [[1, 0, 0], {pose: [2, 0, 0], mode: pass}]\n", "route[1].mode: the last waypoint must be a stop");
  check(head + "route: [{pose: [1, 0, 0], mode: pass, switch_distance: -0.1}, [2, 0, 0]]\n",
        "route[0].switch_distance: must be a finite number >= 0 m");
  check(head + "route: [{pose: [1, 0, 0], mode: pass, switch_distance: .inf}, [2, 0, 0]]\n",
        "route[0].switch_distance: must be a finite number >= 0 m");
  check(head + "route: [{pose: [1, 0, 0], mode: pass, switch_distance: far}, [2, 0, 0]]\n",
        "route[0].switch_distance: must be a number");
  check(head + "route: [{pose: [1, 0, 0], switch_distance: 0.5}, [2, 0, 0]]\n",
        "route[0].switch_distance: only a pass waypoint has one");
}

TEST(Scenario, ARouteIsReadWaypointByWaypoint) {
  const auto dir = std::filesystem::temp_directory_path() / "vsnav_scenario_test";
  std::filesystem::create_directories(dir);
  const auto f = (dir / "route.yaml").string();
  std::ofstream(f) << "world: " << kWorlds << "/thesis_experiment.yaml\nstart: [0, 0, 0]\n"
                   << "route:\n  - [1, 0, 90]\n  - {pose: [2, 1, 0], mode: pass, switch_distance: 0.6}\n"
                   << "  - {pose: [3, 0, -90], mode: pass}\n  - {pose: [4, 0, 0], mode: stop}\n";
  const Scenario s = loadScenario(f);
  ASSERT_EQ(s.route.size(), 4u);
  EXPECT_EQ(s.route[0].mode, WaypointMode::Stop);
  EXPECT_NEAR(s.route[0].pose.theta, M_PI / 2, 1e-12);
  EXPECT_EQ(s.route[0].switch_distance, 0.0);
  EXPECT_EQ(s.route[1].mode, WaypointMode::Pass);
  EXPECT_EQ(s.route[1].switch_distance, 0.6);
  EXPECT_EQ(s.route[2].switch_distance, 0.0);  // the navigator's
  EXPECT_EQ(s.route[3].mode, WaypointMode::Stop);
  EXPECT_NEAR(s.goal.x, 4.0, 1e-12);  // the goal is the route's last pose
  const auto goals = scenarioGoals(s);
  ASSERT_EQ(goals.size(), 4u);
  EXPECT_NEAR(goals[2].theta, -M_PI / 2, 1e-12);
  const Scenario single = loadScenario(std::string(VS_NAV_SIM_DIR) + "/scenarios/thesis.yaml");
  EXPECT_TRUE(single.route.empty());
  ASSERT_EQ(scenarioGoals(single).size(), 1u);
}

TEST(Scenario, PosterSizeIsTheGoals) {
  const Scenario lab = loadScenario(std::string(VS_NAV_SIM_DIR) + "/scenarios/lab_square_poster.yaml");
  ASSERT_TRUE(lab.poster_size);
  EXPECT_EQ(lab.poster_size->first, 0.9);
  EXPECT_EQ(lab.poster_size->second, 0.9);
  const Scenario gallery = loadScenario(std::string(VS_NAV_SIM_DIR) + "/scenarios/gallery_wide_poster.yaml");
  EXPECT_FALSE(gallery.poster_size);
  EXPECT_TRUE(gallery.poster_size_unknown);
  const Scenario thesis = loadScenario(std::string(VS_NAV_SIM_DIR) + "/scenarios/thesis.yaml");
  EXPECT_FALSE(thesis.poster_size);
  EXPECT_FALSE(thesis.poster_size_unknown);
}
