// Stages 5–6 of thesis §2.3.2: split-and-merge polygonal chain (Ramer–Douglas–Peucker)
// with optional least-squares refinement, and the convex polygonal chain (2.4). No ROS.
#pragma once

#include <vector>

#include "vs_nav_obstacles/types.h"

namespace vs_nav_obstacles {

/// Split-and-merge: indices of the vertices of a polygonal chain approximating `pts` to
/// within `threshold` m (thr_p): split at the farthest point while it is farther than the
/// threshold from the chord, then merge neighbouring segments whose union still fits.
/// Always contains the first and last index. O(n log n) on average.
std::vector<int> splitAndMerge(const Points& pts, double threshold);

/// Least-squares refinement: fits a line to the points of each segment (total least
/// squares) and moves each vertex to the intersection of its two segments' lines (the
/// end vertices to their projection on the end lines). A vertex stays where it is when its
/// lines are nearly parallel, fitted to fewer than 5 points, or would move it farther than
/// `max_shift` m.
Points refineChain(const Points& pts, const std::vector<int>& vertices, double max_shift);

/// Convex polygonal chain (Fig. 2.9–2.10): the modified split-and-merge of the thesis —
/// only points on the viewpoint's side of the chord, i.e. with the sign of (2.4) that
/// makes them convex as seen from `viewpoint`, are split at, the farthest first, while
/// farther than `threshold` m. The result has no vertex that is concave as seen from the
/// viewpoint: concave parts of an obstacle (a U opening towards the robot) are bridged.
std::vector<int> convexChain(const Points& pts, const Vec2& viewpoint, double threshold);

/// The same over pts[first..last] only; indices into pts.
std::vector<int> convexChain(const Points& pts, int first, int last, const Vec2& viewpoint, double threshold);

/// True when every interior vertex of `chain` turns towards `viewpoint` (or is collinear
/// within `tolerance` m): what convexChain guarantees.
bool isConvexFrom(const Points& chain, const Vec2& viewpoint, double tolerance = 1e-9);

/// The convex hull of `pts` (Andrew's monotone chain), counter-clockwise, no repeated
/// vertex; fewer than 3 points or all collinear: the extreme points. The convex chain of
/// an obstacle seen from everywhere it was passed (the navigator's memory of it).
Points convexHull(Points pts);

/// `p` strictly inside the counter-clockwise convex polygon `hull` (by more than `margin` m).
bool insideConvex(const Points& hull, const Vec2& p, double margin = 0.0);

}  // namespace vs_nav_obstacles
