// ./vsnav bench control [--runs N] [--seed S] [--law IJP] [--method path_following|potential_field]
//                       [--switching smooth|direct] [--positioning axis|four_step|spherical]
//                       [--positioning-check S] [--force-distance M] [--passage 0|1] [--csv FILE]
//                       [--trace RUN]  (prints that run cycle by cycle)
// The navigator in the closed-loop kinematic harness (ideal corner projections and ideal
// estimation; a laser with 1 cm noise and 0.5 % outliers through the obstacle core) over
// random start poses and obstacle placements in the thesis experiment's room. Prints
// figures; asserts nothing.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "vs_nav_control/harness.h"
#include "vs_nav_common/cli.h"

using namespace vs_nav_control;
namespace cli = vs_nav_common::cli;
using vs_nav_obstacles::testing::Scene;

namespace {

struct Placed {
  bool box;
  Vec2 c;
  double sx, sy, yaw, r;
};

double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}

double distanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 e = b - a;
  const double u = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (a + u * e - p).norm();
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 300;
  int trace_run = -1;
  unsigned seed = 1;
  std::string csv;
  NavigatorParams np = harness::defaultNavigatorParams();
  std::string law, positioning, method, switching;
  cli::Command cmd("bench_control", "[options]",
                   "The navigator in the kinematic harness: random start poses 2.5-5.7 m from the goal with the poster in\n"
                   "view, 0-2 random boxes/cylinders between start and goal, a noisy laser; prints success, errors, clearance,\n"
                   "smoothness, avoidance episodes per obstacle and the cycle cost.");
  cmd.add()("runs", cli::po::value(&runs)->default_value(runs), "random runs")
      ("seed", cli::po::value(&seed)->default_value(seed), "")
      ("law", cli::po::value(&law), "IJP IJPU IJC IJCU PBVS HVS")
      ("method", cli::po::value(&method), "path_following or potential_field")
      ("switching", cli::po::value(&switching), "smooth or direct")
      ("positioning", cli::po::value(&positioning), "axis, four_step, spherical or none")
      ("positioning-check", cli::po::value(&np.positioning_check_time)->default_value(np.positioning_check_time), "s")
      ("force-distance", cli::po::value(&np.positioning_force_distance)->default_value(np.positioning_force_distance), "m")
      ("passage", cli::po::value(&np.passage.enabled)->default_value(np.passage.enabled), "1: doors through their centre line (passage.h), 0: the envelope avoidance alone")
      ("csv", cli::po::value(&csv), "a CSV line per run")
      ("trace", cli::po::value(&trace_run)->default_value(trace_run), "print this run's every cycle");
  cmd.parse(argc, argv);
  if (runs < 1) cmd.fail("--runs must be >= 1");
  bool ok = true;
  if (!law.empty() && (np.servo.law = parseGoalLaw(law, &ok), !ok)) cmd.fail("--law: unknown law '" + law + "'");
  if (!positioning.empty() && (np.positioning = parsePositioning(positioning, &ok), !ok))
    cmd.fail("--positioning: unknown '" + positioning + "'");
  if (!method.empty()) {
    if (method != "path_following" && method != "potential_field") cmd.fail("--method: unknown '" + method + "'");
    np.avoidance.avoidance.method = method == "potential_field" ? AvoidanceMethod::kPotentialField : AvoidanceMethod::kPathFollowing;
  }
  if (!switching.empty()) {
    if (switching != "smooth" && switching != "direct") cmd.fail("--switching: unknown '" + switching + "'");
    np.avoidance.avoidance.switching = switching == "direct" ? Switching::kDirect : Switching::kSmooth;
  }

  const Pose2D goal{5.0, 0.0, 0.0};
  const harness::Poster poster;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto uni = [&](double lo, double hi) { return lo + (hi - lo) * U(rng); };

  int reached = 0, collided = 0, obstacles_total = 0, with_avoidance = 0, with_loss = 0;
  std::map<std::string, int> failures;
  std::vector<double> pos_err, head_err, feature_err, refusals, episodes_one, model_free, clearance, path, mean_dw, max_dwdt, us, us_max, time_s, sign_changes,
      lambda_switches;
  std::ofstream out;
  if (!csv.empty()) {
    out.open(csv);
    out << "run,start_x,start_y,start_theta,obstacles,reached,collided,final,position_error,heading_error,"
           "min_clearance,path_length,time,mean_abs_dw,w_sign_changes,lambda_switches,max_dwdt,us_per_cycle,"
           "us_max,avoidances,view_losses,failure\n";
  }
  const auto t_start = std::chrono::steady_clock::now();
  for (int run = 0; run < runs; ++run) {
    // the room of §3.5.6 and 0-2 obstacles between the start and the goal, apart from each
    // other by more than 2 d+ (the thesis's one-obstacle-at-a-time assumption), away from
    // the walls, the start and the goal
    Scene scene = harness::thesisRoom();
    Pose2D start;
    harness::Harness probe(scene, poster, goal, np.mount, np.safety.robot_radius, harness::HarnessParams{});
    do {
      start.x = uni(-0.5, 2.5);
      start.y = uni(-1.5, 1.5);
      start.theta = std::atan2(poster.center.y() - start.y, poster.center.x() - start.x) + uni(-0.2, 0.2);
    } while (!probe.inView(start));
    const int n = static_cast<int>(rng() % 3);
    std::vector<Placed> placed;
    for (int k = 0, tries = 0; k < n && tries < 200; ++tries) {
      Placed o;
      o.box = U(rng) < 0.6;
      o.sx = uni(0.3, 0.7);
      o.sy = uni(0.3, 0.7);
      o.yaw = uni(-0.8, 0.8);
      o.r = uni(0.15, 0.3);
      const double size = o.box ? 0.5 * std::hypot(o.sx, o.sy) : o.r;
      // somewhere along the way, a little off the straight line
      const double u = uni(0.25, 0.75);
      o.c = Vec2(start.x + u * (goal.x - start.x), start.y + u * (goal.y - start.y)) + Vec2(uni(-0.4, 0.4), uni(-0.4, 0.4));
      bool ok = std::abs(o.c.y()) + size < 2.5 - 1.1 && o.c.x() - size > -1.5 + 1.1 && o.c.x() + size < 6.5 - 1.1;
      ok = ok && (o.c - Vec2(start.x, start.y)).norm() - size > 0.9 && (o.c - Vec2(goal.x, goal.y)).norm() - size > 1.0;
      ok = ok && distanceToSegment(o.c, Vec2(goal.x, goal.y), poster.center.head<2>()) - size > 0.6;
      for (const auto& q : placed) {
        const double sq = q.box ? 0.5 * std::hypot(q.sx, q.sy) : q.r;
        ok = ok && (q.c - o.c).norm() - size - sq > 2 * np.avoidance.avoidance.d_plus;
      }
      if (!ok) continue;
      placed.push_back(o);
      ++k;
    }
    for (const auto& o : placed) {
      if (o.box) scene.box(o.c, o.sx, o.sy, o.yaw);
      else scene.circles.push_back({o.c, o.r});
    }
    obstacles_total += static_cast<int>(placed.size());

    harness::HarnessParams hp;
    hp.laser.noise = 0.01;
    hp.laser.outlier_rate = 0.005;
    hp.laser.seed = seed * 1000 + run;
    hp.max_time = 300.0;
    hp.keep_trace = run == trace_run;
    harness::Harness h(scene, poster, goal, np.mount, np.safety.robot_radius, hp);
    Navigator nav(np);
    const auto r = h.run(nav, start);

    harness::printTrace(r, "trace ");
    if (run == trace_run) {
      for (const auto& o : placed)
        std::printf("trace obstacle %s at %.2f %.2f size %.2f %.2f yaw %.2f r %.2f\n", o.box ? "box" : "cylinder", o.c.x(),
                    o.c.y(), o.sx, o.sy, o.yaw, o.r);
      for (const auto& t : r.transitions) std::printf("trace transition %.1f %s: %s\n", t.stamp, toString(t.to), t.cause.c_str());
    }
    reached += r.reached;
    collided += r.collided;
    with_avoidance += r.avoidances > 0;
    with_loss += r.view_losses > 0;
    if (!r.reached) {
      std::string why = r.collided ? "collision" : (r.failure.empty() ? std::string(toString(r.final_behaviour)) + " at the time limit" : r.failure);
      if (!r.collided && r.final_behaviour == Behaviour::kGoalReached) why = "GOAL_REACHED but outside 2 cm / 1 deg";
      ++failures[why.substr(0, 60)];
    }
    pos_err.push_back(r.position_error);
    head_err.push_back(r.heading_error * 180 / M_PI);
    if (r.final_feature_error >= 0) feature_err.push_back(r.final_feature_error);
    refusals.push_back(r.goal_refusals);
    if (r.avoidances > 0) episodes_one.push_back(r.max_episodes_one_obstacle);
    model_free.push_back(r.model_free_cycles);
    clearance.push_back(r.min_clearance);
    path.push_back(r.path_length);
    mean_dw.push_back(r.mean_abs_dw);
    max_dwdt.push_back(r.max_dwdt);
    us.push_back(r.us_per_cycle);
    us_max.push_back(r.us_per_cycle_max);
    time_s.push_back(r.time);
    sign_changes.push_back(r.w_sign_changes);
    lambda_switches.push_back(r.lambda_switches);
    if (out) {
      out << run << "," << start.x << "," << start.y << "," << start.theta << "," << placed.size() << "," << r.reached << ","
          << r.collided << "," << toString(r.final_behaviour) << "," << r.position_error << "," << r.heading_error << ","
          << r.min_clearance << "," << r.path_length << "," << r.time << "," << r.mean_abs_dw << "," << r.w_sign_changes << ","
          << r.lambda_switches << "," << r.max_dwdt << "," << r.us_per_cycle << "," << r.us_per_cycle_max << ","
          << r.avoidances << "," << r.view_losses << ",\"" << r.failure << "\"\n";
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  std::printf("control: %d runs (seed %u), %s, positioning %s, avoidance %s / %s; %d obstacles in all, "
              "%d runs avoided, %d lost the poster from view\n",
              runs, seed, toString(np.servo.law), toString(np.positioning),
              np.avoidance.avoidance.method == AvoidanceMethod::kPathFollowing ? "path following" : "potential field",
              np.avoidance.avoidance.switching == Switching::kSmooth ? "smooth" : "direct", obstacles_total,
              with_avoidance, with_loss);
  std::printf("  success            %d / %d (%.1f %%), collisions %d\n", reached, runs, 100.0 * reached / runs, collided);
  for (const auto& f : failures) std::printf("  failed: %-60s %d\n", f.first.c_str(), f.second);
  auto row = [](const char* name, const std::vector<double>& v, const char* unit, int digits) {
    std::printf("  %-18s median %.*f  p95 %.*f  max %.*f %s\n", name, digits, pct(v, 0.5), digits, pct(v, 0.95), digits,
                pct(v, 1.0), unit);
  };
  row("position error", pos_err, "m", 4);
  row("heading error", head_err, "deg", 3);
  row("feature error", feature_err, "(normalized |s - s*| at GOAL_REACHED)", 4);
  row("goal refusals", refusals, "(endings the image refused)", 0);
  if (!episodes_one.empty()) row("episodes/obstacle", episodes_one, "(the most one obstacle needed, runs with an avoidance)", 0);
  row("model-free", model_free, "(cycles stepping out of a concavity)", 0);
  std::printf("  %-18s min %.3f  p5 %.3f  median %.3f m (robot disc to the obstacles and walls)\n", "clearance",
              pct(clearance, 0.0), pct(clearance, 0.05), pct(clearance, 0.5));
  row("path length", path, "m", 2);
  row("mission time", time_s, "s", 1);
  row("mean |dw|", mean_dw, "rad/s per cycle", 4);
  row("w sign changes", sign_changes, "", 0);
  row("lambda switches", lambda_switches, "", 0);
  row("max |dw/dt|", max_dwdt, "rad/s^2", 2);
  row("control cycle", us, "us (mean per run)", 1);
  row("slowest cycle", us_max, "us (max per run)", 1);
  std::printf("  suite wall time    %.1f s\n", wall);
  if (!csv.empty()) std::printf("  per-run figures in %s\n", csv.c_str());
  return 0;
}
