#include "vs_nav_control/harness.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>

#include "vs_nav_obstacles/collision.h"
#include "vs_nav_obstacles/pose2d.h"

namespace vs_nav_control::harness {

using vs_nav_obstacles::testing::LaserSpec;

std::vector<Vec3> Poster::corners() const {
  const double viewer = yaw + M_PI;  // the heading of a camera facing the poster
  const Vec3 right(std::sin(viewer), -std::cos(viewer), 0.0), up = Vec3::UnitZ();
  const double hw = width / 2, hh = height / 2;
  return {center - hw * right + hh * up, center + hw * right + hh * up, center + hw * right - hh * up,
          center - hw * right - hh * up};
}

vs_nav_obstacles::testing::Scene thesisRoom() {
  vs_nav_obstacles::testing::Scene s;
  s.polyline({{-1.5, -2.5}, {6.5, -2.5}, {6.5, 2.5}, {-1.5, 2.5}, {-1.5, -2.5}});
  return s;
}

void printTrace(const RunResult& r, const char* prefix, std::size_t every) {
  for (std::size_t i = 0; i < r.trace.size(); i += std::max<std::size_t>(1, every)) {
    const auto& q = r.trace[i];
    std::printf("%s%.1f %.3f %.3f %.3f %s v %.3f w %.3f lam %.2f view %d esc %d dobs %.3f vgo %.3f wgo %.3f wco %.3f %s%s\n",
                prefix, q.t, q.pose.x, q.pose.y, q.pose.theta, toString(q.behaviour), q.cmd.v, q.cmd.w, q.lambda,
                q.in_view, q.escape, q.delta_obs, q.v_go, q.w_go, q.w_co, q.controller.c_str(),
                q.emergency_stop ? " E-STOP" : "");
  }
}

NavigatorParams defaultNavigatorParams() {
  NavigatorParams p;
  p.mount = CameraMount{0.0, 0.0, 0.9};
  return p;
}

Harness::Harness(const vs_nav_obstacles::testing::Scene& scene, const Poster& poster, const Pose2D& goal,
                 const CameraMount& mount, double robot_radius, const HarnessParams& params)
    : scene_(scene),
      poster_(poster),
      corners_(poster.corners()),
      goal_(goal),
      mount_(mount),
      radius_(robot_radius),
      p_(params),
      extractor_(params.extractor) {}

bool Harness::inView(const Pose2D& robot) const {
  for (const auto& c : corners_) {
    Vec2 x;
    if (!projectPoint(robot, mount_, c, x) || !p_.camera.inImage(x)) return false;
  }
  if (p_.occlusion) {
    const Vec2 cam = vs_nav_obstacles::transformPoint(robot, Vec2(mount_.t_x, mount_.t_y));
    for (const auto& c : corners_) {
      const Vec2 to = c.head<2>() - cam;
      const double d = to.norm();
      if (d > 1e-6 && scene_.cast(cam, to / d) < d - 0.02) return false;
    }
  }
  return true;
}

void Harness::setTarget(const Poster& poster, const Pose2D& goal) {
  poster_ = poster;
  corners_ = poster.corners();
  goal_ = goal;
  target_seen_ = false;
}

ObstacleObservation Harness::sense(const Pose2D& robot, double stamp) {
  // cast in the world from the laser's pose, then express the scan in the laser's frame
  LaserSpec L = p_.laser;
  const Vec2 origin = vs_nav_obstacles::transformPoint(robot, Vec2(p_.laser_in_base.x, p_.laser_in_base.y));
  L.angle_min = p_.laser.angle_min + robot.theta + p_.laser_in_base.theta;
  L.seed = static_cast<unsigned>(p_.laser.seed + std::lround(stamp * 1000));
  auto scan = vs_nav_obstacles::testing::scanOf(scene_, L, origin);
  scan.angle_min = p_.laser.angle_min;
  scan.angle_max = p_.laser.angle_min + (p_.laser.beams - 1) * p_.laser.angle_increment;
  const auto ex = extractor_.extract(scan, p_.laser_in_base);
  ObstacleObservation o;
  o.stamp = stamp;
  o.sensor_origin = Vec2(p_.laser_in_base.x, p_.laser_in_base.y);
  for (const auto& ob : ex.obstacles) o.obstacles.push_back(ObstacleModel{ob.spline, ob.points});
  return o;
}

TargetObservation Harness::observe(const Pose2D& robot, double stamp, bool tracking, double last_detection) const {
  TargetObservation t;
  t.stamp = stamp;
  t.last_detection = last_detection;
  // the true homography from the goal's camera to this one, H = R + t nᵀ / d*
  const Eigen::Isometry3d T_w_des = cameraPose(goal_, mount_), T_w_cur = cameraPose(robot, mount_);
  const Eigen::Isometry3d T_cur_des = T_w_cur.inverse() * T_w_des;
  const Vec3 facing(std::cos(poster_.yaw), std::sin(poster_.yaw), 0.0);
  const Vec3 n_des = T_w_des.linear().transpose() * -facing;
  const double d_des = n_des.dot(T_w_des.inverse() * poster_.center);
  t.H_N = T_cur_des.linear() + T_cur_des.translation() * n_des.transpose() / d_des;
  std::vector<Vec2> x;
  bool front = true;
  for (const auto& c : corners_) {
    Vec2 q;
    double depth = 0;
    front = projectPoint(robot, mount_, c, q, &depth) && depth > 0.05 && front;
    x.push_back(q);
  }
  const bool status_tracking = tracking;
  if (status_tracking) t.status = TargetState::kTracking;
  else if (!p_.ideal_estimation || !target_seen_) t.status = TargetState::kLost;
  else t.status = front ? TargetState::kEstimated : TargetState::kBehindCamera;
  if (t.status == TargetState::kTracking || t.status == TargetState::kEstimated) t.corners = x;
  if (p_.plane_known && t.status != TargetState::kLost) {
    Plane pl;
    pl.n = T_w_cur.linear().transpose() * -facing;
    pl.d = pl.n.dot(T_w_cur.inverse() * poster_.center);
    if (pl.d > 0) t.plane = pl;
  }
  return t;
}

RunResult Harness::run(Navigator& first, const Pose2D& start, const CycleHook& hook) {
  Navigator* navp = &first;
  RunResult r;
  Pose2D pose = start;
  Command last;
  double t = 0.0;
  bool tracking = false, was_in_view = false, want_detection = true;
  // the detector: one detection at a time, on the frame it was asked on
  bool detecting = false;
  double detection_due = 0.0, last_detection = -1.0, last_blind_request = -1e9;
  DetectionSample running{};
  struct Seen {
    double t;
    Pose2D pose;
    bool tracking;
  };
  std::deque<Seen> seen;
  double last_lambda = 0.0, sum_dw = 0.0, total_us = 0.0;
  int last_sign = 0;
  for (int k = 0; t <= p_.max_time; ++k, t = k * p_.dt) {
    // the sensors
    navp->onOdometry(OdometrySample{t, pose, last.v, last.w});
    if (k % p_.laser_every == 0) navp->onObstacles(sense(pose, t));
    const bool in_view = inView(pose);
    if (!in_view) tracking = false;
    if (detecting && t >= detection_due - 1e-9) {
      // the answer: found if the poster was in its frame; tracking catches up to now if the
      // poster is still in view
      detecting = false;
      last_detection = running.stamp;
      r.detections.push_back(running);
      if (running.found && in_view) tracking = target_seen_ = true;
    }
    if (!tracking && !detecting) {
      // the tracker asks on every frame while its (ideal) estimate shows the poster or there
      // is none, every blind_detection_period otherwise; the navigator asks when it looks
      const bool estimate_in_view = in_view || !p_.ideal_estimation;
      bool ask = want_detection || estimate_in_view;
      if (!ask && t - last_blind_request >= p_.blind_detection_period - 1e-9) ask = true, last_blind_request = t;
      if (ask) {
        detecting = true;
        detection_due = t + p_.detection_delay;
        running = DetectionSample{t, pose, navp->behaviour(), in_view, std::abs(last.v) > 1e-3 || std::abs(last.w) > 1e-3};
      }
    }
    if (was_in_view && !in_view) {
      ++r.view_losses;
      if (navp->behaviour() == Behaviour::kGoalDriven && r.avoidances == 0) ++r.view_losses_goal_driven;
    }
    was_in_view = in_view;
    // the target of the image taken image_latency ago, stamped then
    seen.push_back(Seen{t, pose, tracking});
    while (seen.size() > 1 && seen[1].t <= t - p_.image_latency + 1e-9) seen.pop_front();
    navp->onTarget(observe(seen.front().pose, seen.front().t, seen.front().tracking, last_detection));

    const auto t0 = std::chrono::steady_clock::now();
    const NavigatorOutput out = navp->update(t);
    want_detection = out.request_detection;
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    total_us += us;
    r.us_per_cycle_max = std::max(r.us_per_cycle_max, us);
    ++r.cycles;

    if (out.transition && out.transition->to == Behaviour::kCollisionAvoidance) ++r.avoidances;
    if (out.emergency_stop) ++r.emergency_stops;
    if (out.model_free) ++r.model_free_cycles;
    // smoothness
    const double dw = out.command.w - last.w;
    sum_dw += std::abs(dw);
    r.max_dwdt = std::max(r.max_dwdt, std::abs(dw) / p_.dt);
    const int sign = out.command.w > 0.02 ? 1 : (out.command.w < -0.02 ? -1 : 0);
    if (sign != 0) {
      if (last_sign != 0 && sign != last_sign) ++r.w_sign_changes;
      last_sign = sign;
    }
    if ((last_lambda > 0) != (out.lambda > 0)) ++r.lambda_switches;
    last_lambda = out.lambda;
    if (p_.keep_trace)
      r.trace.push_back(TraceSample{t, pose, out.command, out.behaviour, out.lambda, in_view, out.escape,
                                    out.errors.delta_obs, out.go.w, out.co.w, out.controller, out.emergency_stop,
                                    out.go.v});

    const double d = scene_.distance(Vec2(pose.x, pose.y));
    r.min_center_distance = std::min(r.min_center_distance, d);
    r.min_clearance = std::min(r.min_clearance, d - radius_);
    if (d < radius_) {
      r.collided = true;
      break;
    }
    r.final_feature_error = out.feature_error;
    if (hook) {
      Navigator* next = hook(out, t, pose);
      if (!next) break;
      if (next != navp) {
        // a hand-over: the tracker starts afresh on the next reference
        navp = next;
        tracking = detecting = false;
        want_detection = true;
        for (auto& q : seen) q.tracking = false;
      }
    } else if (out.behaviour == Behaviour::kGoalReached || out.behaviour == Behaviour::kFailed) {
      break;
    }

    const Pose2D next = vs_nav_obstacles::unicycleStep(pose, out.command.v, out.command.w, p_.dt);
    r.path_length += std::hypot(next.x - pose.x, next.y - pose.y);
    pose = next;
    last = out.command;
  }
  r.time = t;
  r.final_behaviour = navp->behaviour();
  r.transitions = navp->transitions();
  r.goal_refusals = navp->goalRefusals();
  r.max_episodes_one_obstacle = navp->maxEpisodesOnOneObstacle();
  if (!r.transitions.empty() && r.final_behaviour == Behaviour::kFailed) r.failure = r.transitions.back().cause;
  r.position_error = std::hypot(pose.x - goal_.x, pose.y - goal_.y);
  r.heading_error = std::abs(wrapAngle(pose.theta - goal_.theta));
  r.reached = r.final_behaviour == Behaviour::kGoalReached && !r.collided && r.position_error <= 0.02 &&
              r.heading_error <= M_PI / 180;
  r.us_per_cycle = r.cycles ? total_us / r.cycles : 0.0;
  r.mean_abs_dw = r.cycles ? sum_dw / r.cycles : 0.0;
  return r;
}

RouteRunResult runRoute(Harness& h, const std::vector<RouteStopTruth>& truth, const std::vector<RouteWaypoint>& route,
                        const RouteParams& rp, const NavigatorParams& p, const Pose2D& start) {
  RouteRunResult rr;
  RouteSession session(route, rp, 0.0);
  auto paramsFor = [&](std::size_t k) { return paramsForGoal(p, route[k].request); };
  std::unique_ptr<Navigator> nav = std::make_unique<Navigator>(paramsFor(0));
  if (route[0].from_previous) nav->startLeg(*route[0].from_previous);
  h.setTarget(truth[0].poster, truth[0].goal);
  auto score = [&](const Pose2D& pose, std::size_t k) {
    const Pose2D& g = truth[k].goal;
    rr.position_errors.push_back(std::hypot(pose.x - g.x, pose.y - g.y));
    rr.heading_errors.push_back(std::abs(wrapAngle(pose.theta - g.theta)));
    rr.handover_poses.push_back(pose);
  };
  std::vector<std::unique_ptr<Navigator>> done;  // the hook hands the run a pointer: kept alive
  rr.run = h.run(*nav, start, [&](const NavigatorOutput& out, double t, const Pose2D& pose) -> Navigator* {
    const std::size_t k = session.current();
    switch (session.afterCycle(t, out, nav->tracking())) {
      case RouteSession::Step::kContinue: return nav.get();
      case RouteSession::Step::kFailed:
        rr.failure = session.failure();
        rr.transitions.push_back(nav->transitions());
        return nullptr;
      case RouteSession::Step::kReached:
        score(pose, k);
        rr.completed = true;
        rr.transitions.push_back(nav->transitions());
        return nullptr;
      case RouteSession::Step::kHandOver: break;
    }
    score(pose, k);
    rr.transitions.push_back(nav->transitions());
    const std::size_t n = session.current();
    std::unique_ptr<Navigator> next = nav->handOver(paramsFor(n), route[n].from_previous);
    done.push_back(std::move(nav));
    nav = std::move(next);
    h.setTarget(truth[n].poster, truth[n].goal);
    return nav.get();
  });
  rr.reached = session.records().size();
  if (!rr.completed && rr.failure.empty())
    rr.failure = rr.run.collided ? session.label() + ": collision" : session.label() + ": out of time";
  return rr;
}

}  // namespace vs_nav_control::harness
