#include "vs_nav_control/passage.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace vs_nav_control {

std::string validate(const PassageParams& p) {
  std::ostringstream os;
  if (!(p.min_width > 0 && p.max_width > p.min_width)) os << "passage/min_width must be > 0 and < passage/max_width m; ";
  if (!(p.look_ahead > 0) || !(p.station > 0) || !(p.lead > 0) || !(p.beyond >= 0) || !(p.clearance >= 0))
    os << "passage/look_ahead, station, lead must be > 0 m and beyond, clearance >= 0 m; ";
  if (!(p.speed > 0) || !(p.turn_gain > 0) || !(p.w_max > 0)) os << "passage/speed, turn_gain, w_max must be > 0; ";
  return os.str();
}

std::optional<Passage> findPassage(const vs_nav_obstacles::Points& points, const Vec2& from, const Vec2& towards,
                                   const PassageParams& p) {
  if (!p.enabled) return std::nullopt;
  const Vec2 way = towards - from;
  const double len = way.norm();
  if (!(len > 1e-6)) return std::nullopt;
  const Vec2 t = way / len, n(-t.y(), t.x());
  const double reach = std::min(len, p.look_ahead);
  // the points beside the way ahead, in (along, across) coordinates
  std::vector<Vec2> near;
  for (const auto& x : points) {
    const Vec2 r = x - from;
    const double s = r.dot(t), d = r.dot(n);
    if (s > 0 && s < reach + p.station && std::abs(d) < p.max_width) near.emplace_back(s, d);
  }
  // the narrowest free width across the way, station by station
  std::optional<Passage> best;
  double narrowest = 1e9;
  for (double s0 = p.station; s0 <= reach; s0 += p.station) {
    double left = p.max_width, right = p.max_width;
    Vec2 a_local, b_local;
    bool has_left = false, has_right = false;
    for (const auto& q : near) {
      if (std::abs(q.x() - s0) > p.station) continue;
      if (q.y() >= 0 && q.y() < left) left = q.y(), a_local = q, has_left = true;
      if (q.y() < 0 && -q.y() < right) right = -q.y(), b_local = q, has_right = true;
    }
    if (!has_left || !has_right) continue;
    const double w = left + right;
    if (w < p.min_width) return std::nullopt;  // no way through there: not a passage (the avoidance's case)
    if (w > p.max_width || w >= narrowest) continue;
    narrowest = w;
    Passage ps;
    ps.a = from + t * a_local.x() + n * a_local.y();
    ps.b = from + t * b_local.x() + n * b_local.y();
    const Vec2 e = (ps.b - ps.a).normalized();
    ps.normal = Vec2(-e.y(), e.x());
    if (ps.normal.dot(t) < 0) ps.normal = -ps.normal;
    best = ps;
  }
  return best;
}

Command passageCommand(const Pose2D& q, const Passage& s, const PassageParams& p) {
  const Vec2 c = s.centre(), x(q.x, q.y);
  const double along = (x - c).dot(s.normal);
  const Vec2 target = c + s.normal * (along + p.lead);
  const double e = wrapAngle(std::atan2(target.y() - q.y, target.x() - q.x) - q.theta);
  return Command{p.speed * std::max(0.0, std::cos(e)), std::clamp(p.turn_gain * e, -p.w_max, p.w_max)};
}

bool passed(const Pose2D& q, const Passage& s, const PassageParams& p) {
  return (Vec2(q.x, q.y) - s.centre()).dot(s.normal) > p.beyond;
}

}  // namespace vs_nav_control
