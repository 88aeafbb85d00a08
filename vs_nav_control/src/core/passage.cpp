#include "vs_nav_control/passage.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace vs_nav_control {
namespace {

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// The parameter along p->q where it crosses segment a-b (in [0, 1] both), or none.
std::optional<double> crossing(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b) {
  const Vec2 r = q - p, s = b - a;
  const double den = cross(r, s);
  if (std::abs(den) < 1e-12) return std::nullopt;
  const double t = cross(a - p, s) / den, u = cross(a - p, r) / den;
  if (t < 0 || t > 1 || u < 0 || u > 1) return std::nullopt;
  return t;
}

double segmentDistance(const Vec2& x, const Vec2& a, const Vec2& b) {
  const Vec2 e = b - a;
  const double u = std::clamp((x - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (a + u * e - x).norm();
}

}  // namespace

std::string validate(const PassageParams& p) {
  std::ostringstream os;
  if (!(p.min_width > 0 && p.max_width > p.min_width)) os << "passage/min_width must be > 0 and < passage/max_width m; ";
  if (!(p.look_ahead > 0) || !(p.clear_radius > 0) || !(p.lead > 0) || !(p.beyond >= 0))
    os << "passage/look_ahead, clear_radius, lead must be > 0 m and beyond >= 0 m; ";
  if (!(p.speed > 0) || !(p.turn_gain > 0) || !(p.w_max > 0)) os << "passage/speed, turn_gain, w_max must be > 0; ";
  return os.str();
}

std::optional<Passage> findPassage(const std::vector<ObstacleModel>& obstacles, const Vec2& from, const Vec2& towards,
                                   const PassageParams& p) {
  if (!p.enabled) return std::nullopt;
  const Vec2 way = towards - from;
  const double len = way.norm();
  if (!(len > 1e-6)) return std::nullopt;
  const Vec2 end = from + way / len * std::min(len + p.beyond, p.look_ahead);
  std::vector<std::pair<Vec2, std::size_t>> ends;
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const auto& pts = obstacles[i].points;
    if (pts.empty()) continue;
    ends.emplace_back(pts.front(), i);
    if (pts.size() > 1) ends.emplace_back(pts.back(), i);
  }
  std::optional<Passage> best;
  double best_t = 2.0;
  for (std::size_t i = 0; i < ends.size(); ++i)
    for (std::size_t j = i + 1; j < ends.size(); ++j) {
      if (ends[i].second == ends[j].second) continue;
      const Vec2 a = ends[i].first, b = ends[j].first;
      const double w = (b - a).norm();
      if (w < p.min_width || w > p.max_width) continue;
      const auto t = crossing(from, end, a, b);
      if (!t || *t >= best_t) continue;
      // nothing in the gap itself (the edges' own neighbours excepted)
      bool clear = true;
      for (const auto& m : obstacles) {
        for (const auto& x : m.points) {
          if ((x - a).norm() < p.clear_radius || (x - b).norm() < p.clear_radius) continue;
          if (segmentDistance(x, a, b) < p.clear_radius) {
            clear = false;
            break;
          }
        }
        if (!clear) break;
      }
      if (!clear) continue;
      Passage s{a, b};
      const Vec2 e = (b - a) / w;
      s.normal = Vec2(-e.y(), e.x());
      if (s.normal.dot(way) < 0) s.normal = -s.normal;
      best = s;
      best_t = *t;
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
