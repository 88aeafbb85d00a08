// ./vsnav bench sim: real-time factor of the simulator core with all sensors on and each
// sensor alone, ms per rendered image, µs per laser scan (shipped worlds and a cluttered
// 44-box room). Prints figures; asserts nothing.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "vs_nav_sim/simulation.h"
#include "vs_nav_common/cli.h"

namespace cli = vs_nav_common::cli;

using namespace vs_nav_sim;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::int64_t kSec = 1000000000LL;

struct Row {
  std::string what;
  double rtf, ms_per_image, us_per_scan;
};

Row run(const World& w, const std::string& what, bool camera, bool stereo, bool laser, double seconds) {
  SimConfig c;
  c.camera.enabled = camera;
  c.stereo.enabled = stereo;
  c.laser.enabled = laser;
  Simulation sim(w, c);
  SensorSink sink;
  // warm up (renderer contexts, first frames), then measure a gentle arc
  sim.command(0.2, 0.1);
  sim.runUntil(kSec / 2, sink);
  const SimTiming t0 = sim.timing();
  const std::int64_t s0 = sim.now();
  const auto w0 = Clock::now();
  while (sim.now() - s0 < static_cast<std::int64_t>(seconds * kSec)) {
    sim.command(0.2, 0.1);
    sim.runUntil(sim.now() + kSec / 20, sink);
  }
  const double wall = std::chrono::duration<double>(Clock::now() - w0).count();
  const SimTiming& t = sim.timing();
  const double images = double(t.images - t0.images), scans = double(t.scans - t0.scans);
  return {what, 1e-9 * (sim.now() - s0) / wall, images > 0 ? (t.render_ms - t0.render_ms) / images : 0.0,
          scans > 0 ? (t.scan_us - t0.scan_us) / scans : 0.0};
}

World clutteredRoom() {
  // 40 random boxes in a 10 m room (44 boxes counting the walls), as in the figure
  std::string y = "name: cluttered\nseed: 1\nrobot: {start: [0, 0, 0]}\nwalls:\n"
                  "  - {from: [-5, -5], to: [5, -5]}\n  - {from: [5, -5], to: [5, 5]}\n"
                  "  - {from: [5, 5], to: [-5, 5]}\n  - {from: [-5, 5], to: [-5, -5]}\nobstacles:\n";
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-4.5, 4.5), S(0.2, 0.6), A(0, 180);
  int n = 0;
  while (n < 40) {
    const double x = U(rng), yy = U(rng);
    if (std::hypot(x, yy) < 1.0) continue;
    char buf[200];
    std::snprintf(buf, sizeof buf, "  - {type: box, center: [%.3f, %.3f], size: [%.3f, %.3f, 1.0], yaw_deg: %.1f}\n", x, yy,
                  S(rng), S(rng), A(rng));
    y += buf;
    ++n;
  }
  return parseWorld(y, "cluttered", ".");
}

void scanBench(const std::string& name, const World& w) {
  const SceneGeometry g = buildGeometry(w);
  PhysicsWorld phys(g, w.robot.radius, w.robot.height);
  LaserModel m;
  std::vector<double> us;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> X(g.min.x() + 0.5, g.max.x() - 0.5), Y(g.min.y() + 0.5, g.max.y() - 0.5),
      T(-M_PI, M_PI);
  std::vector<Pose2D> poses;
  while (poses.size() < 200) {
    const Pose2D p{X(rng), Y(rng), T(rng)};
    if (phys.clearance(p, 0.3) > 0.05) poses.push_back(p);
  }
  for (int rep = 0; rep < 5; ++rep)
    for (const auto& p : poses) {
      const auto t0 = Clock::now();
      const auto r = phys.castScan(p, m);
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      if (r.empty()) std::printf("?");
    }
  std::sort(us.begin(), us.end());
  std::printf("  %-22s %5zu solid triangles   median %7.1f us   p99 %7.1f us per %d-beam scan\n", name.c_str(),
              phys.solidTriangles(), us[us.size() / 2], us[us.size() * 99 / 100], m.beams);
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = "vs_nav_sim/worlds";
  double seconds = 10.0;
  cli::Command cmd("bench_sim", "[WORLDS_DIR [SECONDS]]",
                   "The simulator's core: real-time factor per sensor set, ms per image, us per scan.");
  cmd.add()("worlds", cli::po::value(&dir)->default_value(dir), "the folder of world files")
      ("seconds", cli::po::value(&seconds)->default_value(seconds), "sim time per row, s");
  cmd.positional("worlds").positional("seconds");
  cmd.parse(argc, argv);
  if (!(seconds > 0)) cmd.fail("SECONDS must be > 0");
  const World thesis = loadWorld(dir + "/thesis_experiment.yaml");
  std::printf("vs_nav_sim benchmark (thesis_experiment world, %.0f s of sim time per row, one thread)\n", seconds);
  std::printf("  %-34s %8s %12s %12s\n", "sensors", "RTF", "ms/image", "us/scan");
  std::vector<Row> rows = {
      run(thesis, "all (mono 30 Hz, stereo 15 Hz, laser)", true, true, true, seconds),
      run(thesis, "all but stereo", true, false, true, seconds),
      run(thesis, "mono camera alone (30 Hz)", true, false, false, seconds),
      run(thesis, "stereo pair alone (15 Hz)", false, true, false, seconds),
      run(thesis, "laser alone (10 Hz)", false, false, true, seconds),
      run(thesis, "none (base + odometry)", false, false, false, seconds),
  };
  for (const auto& r : rows)
    std::printf("  %-34s %7.2fx %12.2f %12.1f\n", r.what.c_str(), r.rtf, r.ms_per_image, r.us_per_scan);
  std::printf("laser ray casting (noise-free, 200 random free poses x 5):\n");
  for (const char* n : {"thesis_experiment", "corridor", "office"}) scanBench(n, loadWorld(dir + "/" + n + ".yaml"));
  scanBench("cluttered (40 boxes+4)", clutteredRoom());
  return 0;
}
