#include "vs_nav_obstacles/segmentation.h"

#include <cmath>

namespace vs_nav_obstacles {

void filterIsolatedPoints(const std::vector<ScanPoint>& in, double jump, std::vector<ScanPoint>& out) {
  out.clear();
  out.reserve(in.size());
  const std::size_t n = in.size();
  bool pending_gap = false;
  for (std::size_t i = 0; i < n; ++i) {
    // (2.3): with cos Δθ ≈ 1 the distance to a neighbour is the range difference
    const bool has_prev = i > 0 && !in[i].gap_before;
    const bool has_next = i + 1 < n && !in[i + 1].gap_before;
    const double dp = has_prev ? in[i].range - in[i - 1].range : 0.0;
    const double dn = has_next ? in[i].range - in[i + 1].range : 0.0;
    const bool jump_prev = !has_prev || std::abs(dp) > jump;
    const bool jump_next = !has_next || std::abs(dn) > jump;
    // a spike: both neighbours on the same side (a missing one agrees with anything)
    const bool same_way = !has_prev || !has_next || (dp > 0) == (dn > 0);
    if (jump_prev && jump_next && same_way) {
      // a removed spike does not break the surface it sat on; an invalid reading before it does
      pending_gap = pending_gap || in[i].gap_before;
      continue;
    }
    out.push_back(in[i]);
    if (pending_gap) out.back().gap_before = true;
    pending_gap = false;
  }
}

void segmentSEF(const std::vector<ScanPoint>& pts, double threshold, int min_points, std::vector<Cluster>& out) {
  out.clear();
  const int n = static_cast<int>(pts.size());
  const double th2 = threshold * threshold;
  int begin = 0;
  for (int i = 1; i <= n; ++i) {
    const bool cut = i == n || pts[i].gap_before || (pts[i].laser - pts[i - 1].laser).squaredNorm() > th2;  // (2.2)
    if (!cut) continue;
    if (i - begin >= min_points) out.push_back({begin, i});
    begin = i;
  }
}

void keepClustered(const std::vector<ScanPoint>& pts, std::vector<Cluster>& clusters, std::vector<ScanPoint>& out) {
  out.clear();
  for (auto& c : clusters) {
    const int begin = static_cast<int>(out.size());
    out.insert(out.end(), pts.begin() + c.begin, pts.begin() + c.end);
    out[begin].gap_before = true;
    c = Cluster{begin, static_cast<int>(out.size())};
  }
}

void mergeClusters(const std::vector<ScanPoint>& pts, const MergeParams& p, std::vector<Cluster>& clusters) {
  if (clusters.size() < 2) return;
  std::size_t w = 0;
  for (std::size_t r = 1; r < clusters.size(); ++r) {
    Cluster& a = clusters[w];
    const Cluster& b = clusters[r];
    const ScanPoint& pa = pts[a.end - 1];
    const ScanPoint& pb = pts[b.begin];
    const double gap = std::abs(static_cast<double>(pb.angle) - static_cast<double>(pa.angle));
    const double allowed = gap > p.angle_threshold ? p.small_distance : p.large_distance;
    if ((pb.laser - pa.laser).norm() <= allowed) {
      a.end = b.end;
    } else {
      clusters[++w] = b;
    }
  }
  clusters.resize(w + 1);
}

}  // namespace vs_nav_obstacles
