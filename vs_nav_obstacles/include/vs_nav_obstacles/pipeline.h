// The whole chapter-2 perception in one call: scan -> points -> filtered points -> SEF
// clusters -> merged clusters -> polygonal chains -> convex chains -> B-splines. No ROS.
#pragma once

#include <string>
#include <vector>

#include "vs_nav_obstacles/bspline.h"
#include "vs_nav_obstacles/chains.h"
#include "vs_nav_obstacles/scan.h"
#include "vs_nav_obstacles/segmentation.h"

namespace vs_nav_obstacles {

struct ExtractorParams {
  double isolated_jump = 0.1;    ///< m, (2.3)
  double sef_threshold = 0.2;    ///< m, Successive Edge Following
  int min_cluster_points = 3;    ///< clusters with fewer points are dropped
  MergeParams merge;             ///< angular-gap merge rule of §2.3.1
  double split_threshold = 0.03; ///< m, split-and-merge thr_p
  bool refine_segments = true;   ///< least-squares refinement of each segment (denoises the corners)
  double convex_threshold = 0.03;///< m, thr_p of the convex chain
  /// A convex chain may bridge a concave part only while the bridge stays at least this
  /// fraction as far from the robot as the points it hides; otherwise the robot stands
  /// inside the concavity (a room's walls, a corridor) and the cluster is split at its
  /// deepest concave corner instead.
  double bridge_ratio = 0.8;
  /// Knots are added along convex-chain edges longer than this (m) so that the spline
  /// follows straight faces instead of bulging between far-apart corners; 0 = the convex
  /// vertices only, as in the thesis.
  double knot_spacing = 0.1;
};

/// Returns "" or a message naming every bad parameter.
std::string validate(const ExtractorParams& p);

/// Knots of the obstacle's spline: the convex chain's vertices (`chain`, indices into the
/// polygon vertices `verts` of the data `pts`, whose data indices are `poly`), plus, along
/// every edge longer than `spacing` m (times its distance / 2 m beyond 2 m), evenly spaced
/// knots on the local mean of the data
/// near them when that mean lies within `tolerance` m of the edge (a face, or a curved
/// surface the edge cuts: the spline follows the surface) and on the edge itself otherwise
/// (a bridged concavity or gap, where the data fall away behind it).
Points splineKnots(const Points& pts, const std::vector<int>& poly, const Points& verts, const std::vector<int>& chain,
                   double spacing, double tolerance);

struct Obstacle {
  int id = 0;
  Points points;              ///< cluster points, base frame
  int first_beam = 0, last_beam = 0;
  Points polygon;             ///< split-and-merge chain (refined if asked)
  Points convex;              ///< convex chain (2.4) of the polygon's vertices
  BSpline spline;             ///< through the convex vertices (and knots added along long edges)
  CurveProjection closest;    ///< of the spline to the base frame's origin
  double free_side = 1.0;     ///< +1: the robot (free space) is left of the chain's direction, -1 right
};

/// Wall time of each stage, microseconds.
struct StageTimes {
  double points = 0, filter = 0, segment = 0, merge = 0, polygon = 0, convex = 0, spline = 0, total = 0;
};

struct Extraction {
  ScanStatus status = ScanStatus::kOk;
  std::string message;  ///< why the list is empty, when status != kOk
  std::vector<Obstacle> obstacles;
  StageTimes times;
};

/// Stateful only for speed (cached beam directions, reused buffers): one per thread.
class ObstacleExtractor {
 public:
  /// Throws std::invalid_argument naming the bad parameters.
  explicit ObstacleExtractor(const ExtractorParams& params);

  /// Runs every stage. `laser_in_base`: the laser's pose in the base frame; the convex
  /// chains are convex as seen from the base frame's origin (the robot). A bad scan
  /// gives an empty list with its status and message, never an exception.
  Extraction extract(const ScanInput& scan, const Pose2D& laser_in_base = Pose2D{});

  const ExtractorParams& params() const { return params_; }

 private:
  /// A run of polygon vertices [lo, hi] that becomes one obstacle, with its convex chain
  /// (indices into the polygon vertices).
  struct Part {
    std::size_t lo, hi;
    std::vector<int> chain;
  };
  /// Splits a cluster's polygon-vertex range [lo, hi] where the robot stands inside a
  /// concavity (a room's walls around it), and computes each part's convex chain.
  void emitParts(const Points& pts, const std::vector<int>& poly, const Points& verts, std::size_t lo, std::size_t hi,
                 int depth, std::vector<Part>& parts) const;

  ExtractorParams params_;
  ScanConverter converter_;
  std::vector<ScanPoint> raw_, filtered_;
  std::vector<Cluster> clusters_;
};

}  // namespace vs_nav_obstacles
