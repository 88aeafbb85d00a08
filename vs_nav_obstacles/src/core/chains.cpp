#include "vs_nav_obstacles/chains.h"

#include <algorithm>
#include <cmath>
#include <utility>


namespace vs_nav_obstacles {
namespace {

/// Farthest point of (a, b) from the chord a-b. Returns -1 if there is none.
/// dist is the distance in metres.
int farthest(const Points& pts, int a, int b, double& dist) {
  const Vec2 d = pts[b] - pts[a];
  const double len = d.norm();
  int best = -1;
  double best_v = -1.0;
  if (len < 1e-12) {
    for (int k = a + 1; k < b; ++k) {
      const double v = (pts[k] - pts[a]).squaredNorm();
      if (v > best_v) best_v = v, best = k;
    }
    dist = best >= 0 ? std::sqrt(best_v) : 0.0;
    return best;
  }
  for (int k = a + 1; k < b; ++k) {
    const double v = std::abs(d.x() * (pts[k].y() - pts[a].y()) - d.y() * (pts[k].x() - pts[a].x()));
    if (v > best_v) best_v = v, best = k;
  }
  dist = best >= 0 ? best_v / len : 0.0;
  return best;
}

bool fits(const Points& pts, int a, int b, double threshold) {
  double d;
  farthest(pts, a, b, d);
  return d <= threshold;
}

}  // namespace

std::vector<int> splitAndMerge(const Points& pts, double threshold) {
  const int n = static_cast<int>(pts.size());
  std::vector<int> out;
  if (n == 0) return out;
  if (n == 1) return {0};
  // split: iterative Ramer–Douglas–Peucker (no recursion depth limit)
  // scratch reused across calls (one per thread): no allocation per cluster
  thread_local std::vector<char> keep;
  thread_local std::vector<std::pair<int, int>> stack;
  keep.assign(static_cast<std::size_t>(n), 0);
  keep[0] = keep[n - 1] = 1;
  stack.assign(1, {0, n - 1});
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    if (b - a < 2) continue;
    double d;
    const int k = farthest(pts, a, b, d);
    if (k >= 0 && d > threshold) {
      keep[k] = 1;
      stack.push_back({a, k});
      stack.push_back({k, b});
    }
  }
  for (int i = 0; i < n; ++i)
    if (keep[i]) out.push_back(i);
  // merge: drop a vertex when the segment joining its neighbours still fits its points
  // (checked in full only when the vertex itself is within the threshold of that segment)
  bool changed = true;
  while (changed && out.size() > 2) {
    changed = false;
    for (std::size_t i = 1; i + 1 < out.size();) {
      const Vec2& a = pts[out[i - 1]];
      const Vec2& b = pts[out[i + 1]];
      const double len = (b - a).norm();
      const bool candidate = len < 1e-12 || std::abs(cross(a, b, pts[out[i]])) / len <= threshold;
      if (candidate && fits(pts, out[i - 1], out[i + 1], threshold)) {
        out.erase(out.begin() + static_cast<long>(i));
        changed = true;
      } else {
        ++i;
      }
    }
  }
  return out;
}

Points refineChain(const Points& pts, const std::vector<int>& v, double max_shift) {
  Points out;
  for (int i : v) out.push_back(pts[i]);
  if (v.size() < 2) return out;
  // total least squares line (point c, unit direction u) of each segment's points
  struct Line {
    Vec2 c, u;
    int n;  // points fitted
  };
  constexpr int kMinFit = 5;  // fewer points do not define a line well enough to move a vertex
  std::vector<Line> lines;
  for (std::size_t s = 0; s + 1 < v.size(); ++s) {
    const int a = v[s], b = v[s + 1];
    Vec2 c = Vec2::Zero();
    for (int k = a; k <= b; ++k) c += pts[k];
    c /= double(b - a + 1);
    double sxx = 0, sxy = 0, syy = 0;
    for (int k = a; k <= b; ++k) {
      const Vec2 d = pts[k] - c;
      sxx += d.x() * d.x();
      sxy += d.x() * d.y();
      syy += d.y() * d.y();
    }
    // principal direction of the scatter matrix [sxx sxy; sxy syy]: the total-least-squares
    // line, from the larger eigenvalue in closed form
    const double half = 0.5 * (sxx - syy);
    const double lambda = 0.5 * (sxx + syy) + std::sqrt(half * half + sxy * sxy);
    Vec2 u = std::abs(sxx - lambda) < std::abs(syy - lambda) ? Vec2(lambda - syy, sxy) : Vec2(sxy, lambda - sxx);
    u = u.norm() > 1e-300 ? Vec2(u.normalized()) : Vec2(1, 0);
    if (u.dot(pts[b] - pts[a]) < 0) u = -u;
    if (b - a < 2) u = (pts[b] - pts[a]).normalized();  // two points: the line through them
    if (!u.allFinite() || u.norm() < 0.5) u = Vec2(1, 0);
    lines.push_back({c, u, b - a + 1});
  }
  auto project = [](const Line& l, const Vec2& p) { return Vec2(l.c + l.u * l.u.dot(p - l.c)); };
  if (lines.front().n >= kMinFit) out.front() = project(lines.front(), pts[v.front()]);
  if (lines.back().n >= kMinFit) out.back() = project(lines.back(), pts[v.back()]);
  for (std::size_t s = 1; s + 1 < v.size(); ++s) {
    const Line& l1 = lines[s - 1];
    const Line& l2 = lines[s];
    if (l1.n < kMinFit || l2.n < kMinFit) continue;
    const double den = l1.u.x() * l2.u.y() - l1.u.y() * l2.u.x();
    if (std::abs(den) < std::sin(5.0 * M_PI / 180.0)) continue;  // nearly parallel: keep the data vertex
    const Vec2 w = l2.c - l1.c;
    const double t = (w.x() * l2.u.y() - w.y() * l2.u.x()) / den;
    const Vec2 x = l1.c + t * l1.u;
    // a refined corner must stay near its data vertex (a badly conditioned intersection,
    // e.g. with a face seen at a grazing angle, would slide it along the other face)
    if ((x - pts[v[s]]).norm() <= max_shift) out[s] = x;
  }
  return out;
}

std::vector<int> convexChain(const Points& pts, const Vec2& viewpoint, double threshold) {
  return convexChain(pts, 0, static_cast<int>(pts.size()) - 1, viewpoint, threshold);
}

std::vector<int> convexChain(const Points& pts, int first, int last, const Vec2& viewpoint, double threshold) {
  const int n = last - first + 1;
  if (n <= 2) {
    std::vector<int> all;
    for (int i = first; i <= last; ++i) all.push_back(i);
    return all;
  }
  // The thesis's modified split-and-merge: split a chord only at the farthest point on the
  // viewpoint's side — the sign of (2.4) for (P_a, P_k, P_b) equal to that of
  // (P_a, viewpoint, P_b) — while farther than the threshold (a one-sided QuickHull).
  // scratch reused across calls (one per thread): no allocation per cluster
  thread_local std::vector<char> keep;
  thread_local std::vector<std::pair<int, int>> stack;
  keep.assign(static_cast<std::size_t>(n), 0);  // keep[i - first]
  keep[0] = keep[n - 1] = 1;
  stack.assign(1, {first, last});
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    if (b - a < 2) continue;
    const Vec2 d = pts[b] - pts[a];
    const double len = d.norm();
    const double sv = cross(pts[a], pts[b], viewpoint);
    const double side = sv >= 0 ? 1.0 : -1.0;  // on the chord: counter-clockwise scans put it left
    int best = -1;
    double best_v = 0.0;
    for (int k = a + 1; k < b; ++k) {
      const double v = side * cross(pts[a], pts[b], pts[k]);  // > 0: on the viewpoint's side
      if (v > best_v) best_v = v, best = k;
    }
    if (best >= 0 && (len < 1e-12 || best_v / len > threshold)) {
      keep[best - first] = 1;
      stack.push_back({a, best});
      stack.push_back({best, b});
    }
  }
  std::vector<int> chain;
  for (int i = 0; i < n; ++i)
    if (keep[i]) chain.push_back(first + i);
  // The threshold can leave a vertex that is slightly concave next to one it skipped:
  // a last pass (Graham's scan about the viewpoint) removes every concave vertex.
  std::vector<int> out;
  for (int i : chain) {
    while (out.size() >= 2) {
      const Vec2& p0 = pts[out[out.size() - 2]];
      const Vec2& p1 = pts[out.back()];
      const double sv = cross(p0, pts[i], viewpoint);
      const double s1 = cross(p0, pts[i], p1);
      if ((sv >= 0 ? s1 : -s1) >= 0) break;  // p1 on the viewpoint's side (or on the chord): convex
      out.pop_back();
    }
    out.push_back(i);
  }
  return out;
}

bool isConvexFrom(const Points& c, const Vec2& viewpoint, double tolerance) {
  for (std::size_t i = 1; i + 1 < c.size(); ++i) {
    const double len = (c[i + 1] - c[i - 1]).norm();
    if (len < 1e-12) continue;
    const double sv = cross(c[i - 1], c[i + 1], viewpoint);
    const double s1 = cross(c[i - 1], c[i + 1], c[i]) / len;  // signed distance of the vertex
    if ((sv >= 0 ? s1 : -s1) < -tolerance) return false;
  }
  return true;
}

Points convexHull(Points pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  Points h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {  // lower hull
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {  // upper hull
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

bool insideConvex(const Points& hull, const Vec2& p, double margin) {
  if (hull.size() < 3) return false;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2& a = hull[i];
    const Vec2& b = hull[(i + 1) % hull.size()];
    const double len = (b - a).norm();
    if (len < 1e-12) continue;
    if (cross(a, b, p) / len <= margin) return false;
  }
  return true;
}

}  // namespace vs_nav_obstacles
