#include "vs_nav_obstacles/pipeline.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vs_nav_obstacles {
namespace {

using Clock = std::chrono::steady_clock;
double us(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); }

/// Angle swept around `v` by the polyline v[lo..hi], rad (signed sum).
double swept(const Points& v, std::size_t lo, std::size_t hi, const Vec2& view) {
  double sum = 0.0;
  for (std::size_t k = lo; k < hi; ++k) {
    const Vec2 a = v[k] - view, b = v[k + 1] - view;
    sum += std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  }
  return sum;
}

/// The vertex of v in (lo, hi) that is most concave as seen from `view` (farthest beyond
/// the chord of its two neighbours, away from the view); -1 if none is concave.
long deepestConcave(const Points& v, std::size_t lo, std::size_t hi, const Vec2& view) {
  long best = -1;
  double best_depth = 1e-9;
  for (std::size_t k = lo + 1; k < hi; ++k) {
    const Vec2 &a = v[k - 1], &p = v[k], &b = v[k + 1];
    const double len = (b - a).norm();
    if (len < 1e-12) continue;
    const double sv = cross(a, b, view);
    const double d = -(sv >= 0 ? 1.0 : -1.0) * cross(a, b, p) / len;  // > 0: away from the viewpoint
    if (d > best_depth) best_depth = d, best = static_cast<long>(k);
  }
  return best;
}

double segmentDistance(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 e = b - a;
  const double l2 = e.squaredNorm();
  const double u = l2 > 0 ? std::clamp((p - a).dot(e) / l2, 0.0, 1.0) : 0.0;
  return (a + u * e - p).norm();
}

}  // namespace

void ObstacleExtractor::emitParts(const Points& pts, const std::vector<int>& poly, const Points& verts, std::size_t lo,
                                  std::size_t hi, int depth, std::vector<Part>& parts) const {
  const Vec2 robot(0.0, 0.0);
  auto split = [&](long k) {
    emitParts(pts, poly, verts, lo, static_cast<std::size_t>(k), depth + 1, parts);
    emitParts(pts, poly, verts, static_cast<std::size_t>(k), hi, depth + 1, parts);
  };
  // A cluster that wraps round the robot by half a turn or more has no side facing it.
  if (hi - lo >= 2 && depth < 32 && std::abs(swept(verts, lo, hi, robot)) >= M_PI - 1e-3) {
    const long k = deepestConcave(verts, lo, hi, robot);
    split(k >= 0 ? k : static_cast<long>(lo + (hi - lo) / 2));
    return;
  }
  // 6. convex chain (2.4) of the part's polygon, as seen from the robot
  std::vector<int> chain = convexChain(verts, static_cast<int>(lo), static_cast<int>(hi), robot, params_.convex_threshold);
  // a bridge that comes much closer to the robot than what it hides: split instead
  if (depth < 32) {
    for (std::size_t e = 0; e + 1 < chain.size(); ++e) {
      const int a = chain[e], b = chain[e + 1];
      if (b - a < 2) continue;
      double hidden = std::numeric_limits<double>::infinity();
      for (int i = poly[a] + 1; i < poly[b]; ++i) hidden = std::min(hidden, pts[i].norm());
      if (segmentDistance(verts[a], verts[b], robot) >= params_.bridge_ratio * hidden) continue;
      const long k = deepestConcave(verts, static_cast<std::size_t>(a), static_cast<std::size_t>(b), robot);
      if (k > static_cast<long>(lo) && k < static_cast<long>(hi)) {
        split(k);
        return;
      }
    }
  }
  parts.push_back(Part{lo, hi, std::move(chain)});
}

Points splineKnots(const Points& pts, const std::vector<int>& poly, const Points& verts, const std::vector<int>& chain,
                   double spacing, double tolerance) {
  Points out;
  if (chain.empty()) return out;
  for (std::size_t e = 0; e + 1 < chain.size(); ++e) {
    const Vec2 A = verts[chain[e]], B = verts[chain[e + 1]];
    const int first = poly[chain[e]], last = poly[chain[e + 1]];  // the data under this edge
    out.push_back(A);
    const double len = (B - A).norm();
    // the spacing grows with the distance beyond 2 m: far surfaces (an 80 m laser's walls)
    // need no 10 cm detail and would cost hundreds of knots
    const double range = (0.5 * (A + B)).norm();
    const double edge_spacing = spacing * std::max(1.0, range / 2.0);
    if (!(spacing > 0) || len <= edge_spacing) continue;
    const Vec2 u = (B - A) / len;
    const int extra = static_cast<int>(std::ceil(len / edge_spacing)) - 1;
    const double step = len / (extra + 1);
    int lo = first;  // sliding window over the data, ordered along the edge
    for (int k = 1; k <= extra; ++k) {
      const double s0 = (k - 0.5) * step, s1 = (k + 0.5) * step;
      while (lo < last && (pts[lo] - A).dot(u) < s0) ++lo;
      Vec2 sum = Vec2::Zero();
      int n = 0;
      for (int i = lo; i <= last && (pts[i] - A).dot(u) <= s1; ++i) sum += pts[i], ++n;
      Vec2 knot = A + u * (k * step);
      if (n >= 2) {
        const Vec2 m = sum / n;
        // the surface itself where it runs along the edge (a face, a curve the edge cuts);
        // the edge where the data fall away behind it (a bridged concavity or gap)
        if (std::abs(cross(A, B, m)) / len <= tolerance) knot = m;
      }
      out.push_back(knot);
    }
  }
  out.push_back(verts[chain.back()]);
  return out;
}

std::string validate(const ExtractorParams& p) {
  std::ostringstream os;
  auto positive = [&](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) os << name << " must be finite and > 0 (got " << v << "); ";
  };
  positive(p.isolated_jump, "isolated_jump");
  positive(p.sef_threshold, "sef_threshold");
  positive(p.split_threshold, "split_threshold");
  positive(p.convex_threshold, "convex_threshold");
  if (!(p.bridge_ratio >= 0.0 && p.bridge_ratio <= 1.0)) os << "bridge_ratio must be in [0, 1] (got " << p.bridge_ratio << "); ";
  if (!(p.knot_spacing >= 0.0) || !std::isfinite(p.knot_spacing)) os << "knot_spacing must be >= 0 m (got " << p.knot_spacing << "); ";
  positive(p.merge.small_distance, "merge/small_distance");
  positive(p.merge.large_distance, "merge/large_distance");
  if (!(p.merge.angle_threshold >= 0.0) || !(p.merge.angle_threshold < M_PI))
    os << "merge/angle_threshold must be in [0, pi) rad (got " << p.merge.angle_threshold << "); ";
  if (p.min_cluster_points < 1 || p.min_cluster_points > 10000)
    os << "min_cluster_points must be in 1..10000 (got " << p.min_cluster_points << "); ";
  return os.str();
}

ObstacleExtractor::ObstacleExtractor(const ExtractorParams& params) : params_(params) {
  const auto err = validate(params_);
  if (!err.empty()) throw std::invalid_argument(err);
}

Extraction ObstacleExtractor::extract(const ScanInput& scan, const Pose2D& laser_in_base) {
  Extraction ex;
  const auto t0 = Clock::now();
  ex.status = validateScan(scan, &ex.message);
  if (ex.status != ScanStatus::kOk) {
    ex.times.total = us(t0, Clock::now());
    return ex;
  }
  // 1. points (2.1)
  converter_.convert(scan, laser_in_base, raw_);
  const auto t1 = Clock::now();
  if (static_cast<int>(raw_.size()) < params_.min_cluster_points) {
    ex.status = ScanStatus::kTooFewReadings;
    ex.message = "only " + std::to_string(raw_.size()) + " valid reading(s), fewer than min_cluster_points = " +
                 std::to_string(params_.min_cluster_points);
    ex.times.total = us(t0, Clock::now());
    return ex;
  }
  // 2. isolated points (2.3)
  filterIsolatedPoints(raw_, params_.isolated_jump, filtered_);
  const auto t2 = Clock::now();
  // 3. Successive Edge Following, small clusters dropped
  segmentSEF(filtered_, params_.sef_threshold, params_.min_cluster_points, clusters_);
  keepClustered(filtered_, clusters_, raw_);  // raw_ now holds the clustered points
  const auto t3 = Clock::now();
  // 4. merging by angular gap
  mergeClusters(raw_, params_.merge, clusters_);
  const auto t4 = Clock::now();

  const Vec2 robot(0.0, 0.0);
  double t_poly = 0, t_convex = 0, t_spline = 0;
  Points pts, verts;
  std::vector<Part> parts;
  for (const Cluster& c : clusters_) {
    pts.clear();
    for (int i = c.begin; i < c.end; ++i) pts.push_back(raw_[i].base.cast<double>());
    // 5. split-and-merge polygonal chain, refined by least squares if asked
    const auto a = Clock::now();
    const std::vector<int> poly = splitAndMerge(pts, params_.split_threshold);
    verts.clear();
    if (params_.refine_segments) {
      verts = refineChain(pts, poly, params_.split_threshold);
    } else {
      for (int k : poly) verts.push_back(pts[k]);
    }
    const auto b = Clock::now();
    t_poly += us(a, b);
    // 6. convex chains, splitting clusters that enclose the robot
    parts.clear();
    emitParts(pts, poly, verts, 0, poly.size() - 1, 0, parts);
    const auto d = Clock::now();
    t_convex += us(b, d);
    for (const Part& part : parts) {
      Obstacle o;
      o.id = static_cast<int>(ex.obstacles.size());
      const int first = poly[part.lo], last = poly[part.hi];
      o.points.assign(pts.begin() + first, pts.begin() + last + 1);
      o.first_beam = raw_[c.begin + first].beam;
      o.last_beam = raw_[c.begin + last].beam;
      o.polygon.assign(verts.begin() + static_cast<long>(part.lo), verts.begin() + static_cast<long>(part.hi) + 1);
      for (int k : part.chain) o.convex.push_back(verts[k]);
      // 7. B-spline through the convex vertices (2.5)-(2.8)
      const auto e0 = Clock::now();
      o.spline = BSpline::interpolate(splineKnots(pts, poly, verts, part.chain, params_.knot_spacing, params_.convex_threshold));
      o.closest = o.spline.project(robot);
      o.free_side = o.convex.size() >= 2 && cross(o.convex.front(), o.convex.back(), robot) < 0 ? -1.0 : 1.0;
      t_spline += us(e0, Clock::now());
      ex.obstacles.push_back(std::move(o));
    }
  }
  const auto t5 = Clock::now();
  ex.times.points = us(t0, t1);
  ex.times.filter = us(t1, t2);
  ex.times.segment = us(t2, t3);
  ex.times.merge = us(t3, t4);
  ex.times.polygon = t_poly;
  ex.times.convex = t_convex;
  ex.times.spline = t_spline;
  ex.times.total = us(t0, t5);
  return ex;
}

}  // namespace vs_nav_obstacles
