// Stages 2–4 of thesis §2.3.1: isolated-point filter (2.3), Successive Edge Following
// segmentation, merging of adjacent clusters by their angular gap. No ROS.
#pragma once

#include <vector>

#include "vs_nav_obstacles/scan.h"

namespace vs_nav_obstacles {

/// A run of consecutive points [begin, end) of the filtered point list.
struct Cluster {
  int begin = 0;
  int end = 0;
  int size() const { return end - begin; }
};

/// (2.3): removes the "salt and pepper" points — a point whose range jumps by more than
/// `jump` m from both neighbours, the same way (a spike; a missing neighbour counts as a
/// jump). A point on a surface seen at a grazing angle, whose ranges rise steadily, is kept.
/// A removed point does not break the sequence (SEF then judges its neighbours by their
/// distance); a gap before it is carried over to the next surviving point.
void filterIsolatedPoints(const std::vector<ScanPoint>& in, double jump, std::vector<ScanPoint>& out);

/// Successive Edge Following: consecutive points closer than `threshold` m (2.2) and not
/// separated by an invalid reading belong to one cluster; clusters of fewer than
/// `min_points` points are dropped.
void segmentSEF(const std::vector<ScanPoint>& pts, double threshold, int min_points, std::vector<Cluster>& out);

/// Keeps only the points of `clusters` (in order) and re-indexes the clusters to tile the
/// result; the first point of each cluster gets gap_before.
void keepClustered(const std::vector<ScanPoint>& pts, std::vector<Cluster>& clusters, std::vector<ScanPoint>& out);

struct MergeParams {
  double angle_threshold = 0.035;  ///< rad: angular gap above which a gap counts as "large"
  double small_distance = 0.2;     ///< m: merge distance across a large angular gap
  double large_distance = 0.6;     ///< m: merge distance across a small angular gap
};

/// Merges adjacent clusters (in scan order) whose nearest points — the last of one and the
/// first of the next — are closer than the distance the angular gap between them allows.
/// A merged cluster spans the points in between, so pass clusters that tile `pts` (see
/// keepClustered); clusters must be sorted and disjoint.
void mergeClusters(const std::vector<ScanPoint>& pts, const MergeParams& p, std::vector<Cluster>& clusters);

}  // namespace vs_nav_obstacles
