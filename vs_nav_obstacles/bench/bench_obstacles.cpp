// ./vsnav bench obstacles: time per stage and per scan (median, 99th percentile) of the
// whole pipeline on scans ray-cast in the shipped worlds (683, 1081 and 1441 beams over
// the Hokuyo's 240°, noise on), and its accuracy against the worlds' true geometry.
// Prints figures; asserts nothing. One thread.
#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "vs_nav_obstacles/pipeline.h"
#include "vs_nav_sim/geometry.h"
#include "vs_nav_sim/physics.h"
#include "vs_nav_sim/world_geometry.h"
#include "vs_nav_common/cli.h"

namespace cli = vs_nav_common::cli;

namespace vo = vs_nav_obstacles;
namespace vs = vs_nav_sim;

namespace {

struct Sample {
  vo::ScanInput scan;
  vs::Pose2D robot;
  vo::Pose2D laser_in_base;
};

double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
}

std::vector<Sample> scans(const vs::World& w, int beams, int count, unsigned seed) {
  const vs::SceneGeometry g = vs::buildGeometry(w);
  vs::PhysicsWorld phys(g, w.robot.radius, w.robot.height);
  vs::LaserModel m;  // Hokuyo defaults: 5 m, 1 cm noise, 0.5 % outliers
  m.beams = beams;
  m.angle_increment = (683 - 1) * (2 * M_PI / 1024) / (beams - 1);  // the same 239.8 deg
  m.angle_min = -0.5 * (beams - 1) * m.angle_increment;
  std::mt19937 rng(seed);
  std::mt19937_64 noise(seed);
  std::uniform_real_distribution<double> X(g.min.x() + 0.3, g.max.x() - 0.3), Y(g.min.y() + 0.3, g.max.y() - 0.3),
      T(-M_PI, M_PI);
  std::vector<Sample> out;
  while (static_cast<int>(out.size()) < count) {
    const vs::Pose2D p{X(rng), Y(rng), T(rng)};
    if (vs::signedDistance(w, {p.x, p.y}) < w.robot.radius + 0.05) continue;
    Sample s;
    s.robot = p;
    auto r = phys.castScan(p, m);
    vs::addLaserNoise(r, m, noise);
    s.scan.angle_min = m.angle_min;
    s.scan.angle_increment = m.angle_increment;
    s.scan.angle_max = m.angleMax();
    s.scan.range_min = m.range_min;
    s.scan.range_max = m.range_max;
    s.scan.ranges = std::move(r);
    s.laser_in_base = vo::Pose2D{m.mount.x, m.mount.y, m.mount.yaw};
    out.push_back(std::move(s));
  }
  return out;
}

void timing(const char* label, const std::vector<Sample>& in) {
  vo::ObstacleExtractor ex{vo::ExtractorParams{}};
  std::vector<double> st[8];
  for (int rep = 0; rep < 5; ++rep)
    for (const auto& s : in) {
      const auto r = ex.extract(s.scan, s.laser_in_base);
      const auto& t = r.times;
      const double v[8] = {t.points, t.filter, t.segment, t.merge, t.polygon, t.convex, t.spline, t.total};
      for (int k = 0; k < 8; ++k) st[k].push_back(v[k]);
    }
  std::printf("  %-26s", label);
  for (int k = 0; k < 8; ++k) std::printf(" %5.1f/%-5.1f", pct(st[k], 0.5), pct(st[k], 0.99));
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = "vs_nav_sim/worlds";
  cli::Command cmd("bench_obstacles", "[WORLDS_DIR]",
                   "The laser obstacle pipeline on simulated scans (683/1081/1441 beams): us per stage and per scan, accuracy\n"
                   "against the true geometry.");
  cmd.add()("worlds", cli::po::value(&dir)->default_value(dir), "the folder of world files");
  cmd.positional("worlds");
  cmd.parse(argc, argv);
  const char* worlds[] = {"thesis_experiment", "corridor", "office"};
  std::printf("vs_nav_obstacles benchmark: whole pipeline per scan, 200 random poses per world x 5 runs, one thread\n");
  std::printf("times in us, median/p99:     points       filter       segment      merge        polygon      convex       spline       TOTAL\n");
  for (int beams : {683, 1081, 1441}) {
    std::vector<Sample> all;
    for (const char* n : worlds) {
      auto s = scans(vs::loadWorld(dir + "/" + n + ".yaml"), beams, 200, 1);
      if (beams == 683) timing((std::string(n) + " 683").c_str(), s);
      all.insert(all.end(), s.begin(), s.end());
    }
    timing(("all worlds, " + std::to_string(beams) + " beams").c_str(), all);
  }

  // accuracy against the true geometry (683 beams, noise on)
  std::printf("accuracy (683 beams, 1 cm range noise, 0.5 %% outliers), per obstacle:\n");
  for (const char* n : worlds) {
    const vs::World w = vs::loadWorld(dir + "/" + n + ".yaml");
    const auto in = scans(w, 683, 200, 2);
    vo::ObstacleExtractor ex{vo::ExtractorParams{}};
    std::vector<double> hausdorff, depth;
    std::size_t obstacles = 0, cutting = 0, samples = 0, inside = 0;
    for (const auto& s : in) {
      const auto r = ex.extract(s.scan, s.laser_in_base);
      const double c = std::cos(s.robot.theta), sn = std::sin(s.robot.theta);
      for (const auto& o : r.obstacles) {
        ++obstacles;
        double worst = 0, deepest = 0;
        for (const auto& p : o.spline.sample(20)) {
          const Eigen::Vector2d m(s.robot.x + c * p.x() - sn * p.y(), s.robot.y + sn * p.x() + c * p.y());
          const double d = vs::signedDistance(w, m, 0.3);
          worst = std::max(worst, std::abs(d));
          deepest = std::min(deepest, d);
          ++samples;
          inside += d < -0.02;  // beyond 2 sigma of the range noise
        }
        hausdorff.push_back(worst);
        depth.push_back(-deepest);
        cutting += deepest < -0.02;
      }
    }
    std::printf("  %-18s %5zu obstacles: spline-to-surface distance median %.3f m, p90 %.3f m; "
                "inside an obstacle by > 2 cm: %.1f %% of obstacles, %.2f %% of spline samples (deepest p99 %.3f m)\n",
                n, obstacles, pct(hausdorff, 0.5), pct(hausdorff, 0.9), 100.0 * cutting / std::max<std::size_t>(1, obstacles),
                100.0 * inside / std::max<std::size_t>(1, samples), pct(depth, 0.99));
  }
  std::printf("(the spline-to-surface distance includes the bridges a convex chain puts across concave parts and\n"
              " gaps, where the spline is in free space by design)\n");
  return 0;
}
