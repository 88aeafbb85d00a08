// Occlusion: a poster counts as in view only when nothing solid stands between the camera
// and its corners and centre (visibility.h, Simulation::posterCornersInView).
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "vs_nav_sim/scenario.h"
#include "vs_nav_sim/simulation.h"
#include "vs_nav_sim/visibility.h"

using namespace vs_nav_sim;

namespace {

const std::string kWorlds = std::string(VS_NAV_SIM_DIR) + "/worlds";

SimConfig cameraOnly() {
  SimConfig c;
  c.stereo.enabled = false;
  c.laser.enabled = false;
  return c;
}

/// A 7 x 6 m room; two posters side by side on the far wall (x = 6), 1.4 m apart, seen
/// wholly from the start (0, 0) looking along +x; `extra` adds walls or obstacles.
World room(const std::string& extra_walls, const std::string& obstacles) {
  const std::string yaml = std::string(R"(
name: occlusion
robot: {start: [0, 0, 0]}
posters:
  - {image: posters/starry_night_portrait.jpg, center: [5.945, -0.7, 0.9], yaw_deg: 180, width: 0.456, height: 0.6}
  - {image: posters/starry_night_portrait.jpg, center: [5.945, 0.7, 0.9], yaw_deg: 180, width: 0.456, height: 0.6}
walls:
  - {from: [-1, -3], to: [6, -3]}
  - {from: [6, -3], to: [6, 3]}
  - {from: [6, 3], to: [-1, 3]}
  - {from: [-1, 3], to: [-1, -3]}
)") + extra_walls + "\nobstacles: [" + obstacles + "]\n";
  return parseWorld(yaml, "occlusion.yaml", kWorlds);
}

/// The posters posterCornersInView returns from the start, as the world's indices (by the
/// side of the image they are on): 0 = the right one (y = -0.7), 1 = the left one (y = +0.7).
std::vector<int> seen(const World& w) {
  Simulation sim(w, cameraOnly());
  std::vector<int> out;
  for (const auto& q : sim.posterCornersInView({0, 0, 0})) out.push_back(q[0].x() < 319.5 ? 1 : 0);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(Visibility, PosterCornersAreTheImagesCorners) {
  Poster p;
  p.center = {2, 1, 1};
  p.yaw = M_PI;  // facing -x: a viewer at x < 2 has +y on their left
  p.width = 0.6;
  p.height = 0.4;
  const auto c = posterCorners(p);
  EXPECT_TRUE(c[0].isApprox(Eigen::Vector3d(2, 1.3, 1.2)));  // top-left
  EXPECT_TRUE(c[1].isApprox(Eigen::Vector3d(2, 0.7, 1.2)));  // top-right
  EXPECT_TRUE(c[2].isApprox(Eigen::Vector3d(2, 0.7, 0.8)));
  EXPECT_TRUE(c[3].isApprox(Eigen::Vector3d(2, 1.3, 0.8)));
}

TEST(Visibility, BothPostersInAnOpenRoomThePosterOnItsWallIsNotHiddenByIt) {
  EXPECT_EQ(seen(room("", "")), (std::vector<int>{0, 1}));
}

TEST(Visibility, APosterBehindAPartitionIsNotReturnedTheOneInFrontIs) {
  // a partition across the left poster's (index 1) line of sight, 2.5 m tall
  EXPECT_EQ(seen(room("  - {from: [3, 0.15], to: [3, 2.0]}", "")), (std::vector<int>{0}));
  // the same partition reaching only half-way across: two corners hidden are enough
  EXPECT_EQ(seen(room("  - {from: [3, 0.45], to: [3, 2.0]}", "")), (std::vector<int>{0}));
  // a partition short of the sight lines hides nothing
  EXPECT_EQ(seen(room("  - {from: [3, 0.65], to: [3, 2.0]}", "")), (std::vector<int>{0, 1}));
}

TEST(Visibility, AnObstacleBelowTheLineOfSightDoesNotOcclude) {
  // the sight line to the bottom corners (z 0.6 at 6 m from the camera at 0.9 m) is 0.75 m
  // up at x = 3: a 0.5 m box under it hides nothing, a 1.0 m box hides the poster
  const std::string low = "{type: box, center: [3, 0.7], size: [0.4, 1.2, 0.5]}";
  const std::string high = "{type: box, center: [3, 0.7], size: [0.4, 1.2, 1.0]}";
  EXPECT_EQ(seen(room("", low)), (std::vector<int>{0, 1}));
  EXPECT_EQ(seen(room("", high)), (std::vector<int>{0}));
  // a low wall likewise
  EXPECT_EQ(seen(room("  - {from: [3, 0.1], to: [3, 1.5], height: 0.5}", "")), (std::vector<int>{0, 1}));
}

TEST(Visibility, AThinPostBeforeThePostersCentreHidesIt) {
  // between the corners' sight lines (0.11 m either side at x = 3), on the centre's
  const std::string post = "{type: cylinder, center: [3, 0.35], radius: 0.03, height: 2.0}";
  EXPECT_EQ(seen(room("", post)), (std::vector<int>{0}));
  const World w = room("", post);
  Simulation sim(w, cameraOnly());
  const Eigen::Vector3d eye(0, 0, 0.9);
  for (const auto& c : posterCorners(w.posters[1])) EXPECT_TRUE(inSight(sim.physics(), eye, c));
  EXPECT_FALSE(inSight(sim.physics(), eye, w.posters[1].center));
  EXPECT_FALSE(posterUnoccluded(sim.physics(), w.posters[1], eye));
  EXPECT_TRUE(posterUnoccluded(sim.physics(), w.posters[0], eye));
}

TEST(Visibility, InSightIsThreeDimensional) {
  const World w = room("", "{type: box, center: [3, 0], size: [0.4, 0.4, 0.5]}");
  Simulation sim(w, cameraOnly());
  EXPECT_TRUE(inSight(sim.physics(), {0, 0, 0.9}, {5, 0, 0.9}));    // over the box
  EXPECT_FALSE(inSight(sim.physics(), {0, 0, 0.3}, {5, 0, 0.3}));   // through it
  EXPECT_TRUE(inSight(sim.physics(), {0, 0, 0.3}, {2.81, 0, 0.3}));  // 1 cm into it: within the 2 cm margin
  EXPECT_FALSE(inSight(sim.physics(), {0, 0, 0.3}, {2.81, 0, 0.3}, 0.0));
  EXPECT_TRUE(inSight(sim.physics(), {0, 0, 0.3}, {0.01, 0, 0.3}));  // closer than the margin
  EXPECT_FALSE(inSight(sim.physics(), {0, 0, 0.9}, {7, 0, 0.9}));   // beyond the far wall
}

TEST(Visibility, EveryShippedScenarioShowsOnePosterFromEachPlaceToReach) {
  // each goal, and each waypoint of a route, is a reference: exactly one poster wholly in
  // view and unoccluded there (scenario.py's check_route_views says the same in Python)
  int routes = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(VS_NAV_SIM_DIR) + "/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    const Scenario s = loadScenario(e.path().string());
    Simulation sim(scenarioWorld(s), cameraOnly());
    const auto goals = scenarioGoals(s);
    for (std::size_t k = 0; k < goals.size(); ++k)
      EXPECT_EQ(sim.posterCornersInView(goals[k]).size(), 1u) << e.path().filename() << " place " << k;
    routes += !s.route.empty();
  }
  EXPECT_GE(routes, 2);
}

TEST(Visibility, InTheThreeRoomsTheNextRoomsPosterIsHiddenByThePartitions) {
  const World w = loadWorld(kWorlds + "/three_rooms.yaml");
  Simulation sim(w, cameraOnly());
  // from B's waypoint looking north-east, towards C's east poster: behind the B | C wall
  const double bearing = std::atan2(6.75 - 2.25, 9.944 - 8.0);
  EXPECT_TRUE(sim.posterCornersInView({8.0, 2.25, bearing}).empty());
  EXPECT_FALSE(posterUnoccluded(sim.physics(), w.posters[2], {8.0, 2.25, 0.9}));
  // and from C's west waypoint, room A's poster is behind the A | C wall
  EXPECT_FALSE(posterUnoccluded(sim.physics(), w.posters[0], {2.0, 6.75, 0.9}));
  // once through the B-C door, facing east: C's east poster, and only it
  EXPECT_EQ(sim.posterCornersInView({8.0, 6.75, 0.0}).size(), 1u);
  EXPECT_TRUE(posterUnoccluded(sim.physics(), w.posters[2], {8.0, 6.75, 0.9}));
}
