#include "vs_nav_control/model_free.h"

#include <cmath>
#include <sstream>

#include "vs_nav_obstacles/collision.h"

namespace vs_nav_control {

std::string validate(const ModelFreeParams& p) {
  std::ostringstream os;
  if (!(p.v_max > 0) || !(p.w_max > 0)) os << "model-free v_max and w_max must be > 0; ";
  if (!(p.horizon > 0) || !(p.dt > 0 && p.dt <= p.horizon)) os << "model-free horizon must be > 0 s and 0 < dt <= horizon; ";
  if (!(p.clearance > 0)) os << "model-free clearance must be > 0 m; ";
  if (p.v_samples < 2 || p.w_samples < 3) os << "model-free needs >= 2 speeds and >= 3 turn rates; ";
  return os.str();
}

ModelFreeStep modelFreeStep(const vs_nav_obstacles::Points& points, const Pose2D& robot, const Vec2& toward,
                            const ModelFreeParams& p) {
  ModelFreeStep best;
  double best_score = -1e18;
  const double start = (Vec2(robot.x, robot.y) - toward).norm();
  for (int i = 0; i < p.v_samples; ++i) {
    const double v = p.v_max * double(i) / double(p.v_samples - 1);
    for (int j = 0; j < p.w_samples; ++j) {
      const double w = -p.w_max + 2 * p.w_max * double(j) / double(p.w_samples - 1);
      const auto pred = vs_nav_obstacles::predictCollision(
          {points}, robot,
          [v, w](const Pose2D&, double, double& vv, double& ww) {
            vv = v;
            ww = w;
          },
          p.horizon, p.dt, p.clearance);
      if (pred.collides) continue;
      const Pose2D end = vs_nav_obstacles::unicycleStep(robot, v, w, p.horizon);  // an exact arc: one step
      double progress = start - (Vec2(end.x, end.y) - toward).norm();
      if (v == 0.0) {
        // in place: no progress, but a heading that faces the way out is worth turning to
        const double e = std::atan2(toward.y() - robot.y, toward.x() - robot.x);
        progress = -1e-3 * std::abs(wrapAngle(e - end.theta));
      }
      const double score = progress + 1e-4 * v;
      if (score > best_score) {
        best_score = score;
        best.command = Command{v, w};
        best.found = true;
        best.progress = progress;
      }
    }
  }
  return best;
}

}  // namespace vs_nav_control
