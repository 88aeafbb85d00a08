// Stage 7: cubic B-spline interpolating the convex chain's vertices, thesis (2.5)–(2.8)
// and Appendix A.1, with relaxed ends; evaluation, projection, path-following errors. No ROS.
#pragma once

#include <vector>

#include "vs_nav_obstacles/types.h"

namespace vs_nav_obstacles {

/// Closest point of a curve to a query point.
struct CurveProjection {
  double t = 0.0;          ///< curve parameter in [0, segments]
  Vec2 point{0, 0};        ///< closest point on the curve
  double distance = 0.0;   ///< |query - point|, m
  double side = 0.0;       ///< +1 when the query is left of the curve's direction, -1 right
  Vec2 tangent{1, 0};      ///< unit tangent at `point`, along increasing t
  double curvature = 0.0;  ///< signed curvature at `point` (+: turning left along t), 1/m
};

/// The errors (2.10) of path following (2.11) with respect to the curve itself, in the
/// Frenet frame at the robot's orthogonal projection, oriented along the robot's motion.
struct PathErrors {
  double delta_obs = 0.0;  ///< m: robot's ordinate in the Frenet frame (+: left of the curve as the robot moves)
  double alpha_obs = 0.0;  ///< rad: robot heading minus the oriented tangent's, wrapped
  double chi_obs = 0.0;    ///< 1/m: curvature along the robot's direction (+: curve turns left)
  int direction = 1;       ///< +1: the robot moves along increasing t, -1 against
  CurveProjection projection;
};

class BSpline {
 public:
  BSpline() = default;

  /// Interpolates vertices S_0..S_n (2.5): solves M B = S (2.6) for the de Boor points
  /// with the tridiagonal (Thomas) algorithm in O(n) — M is never inverted (2.8). Relaxed
  /// ends: S''= 0 at S_0 and S_n. One vertex gives a point, two a straight segment.
  static BSpline interpolate(Points vertices);

  const Points& vertices() const { return vertices_; }
  const Points& controlPoints() const { return control_; }
  int segments() const { return static_cast<int>(vertices_.size()) - 1; }  ///< t in [0, segments]
  bool empty() const { return vertices_.empty(); }

  Vec2 point(double t) const;
  Vec2 derivative(double t) const;
  Vec2 secondDerivative(double t) const;
  Vec2 tangent(double t) const;    ///< unit
  double curvature(double t) const;  ///< signed, 1/m

  /// Closest point to `p` (coarse sampling then Newton on (S(t) - p)·S'(t) = 0 per piece).
  CurveProjection project(const Vec2& p) const;

  /// Errors (2.10) of a robot at `robot` with respect to this curve.
  PathErrors pathErrors(const Pose2D& robot) const;

  /// `per_segment` samples per piece, both ends included.
  Points sample(int per_segment) const;

 private:
  /// Piece i in [0, n-1] and local parameter u in [0, 1] for a global t.
  void locate(double t, int& i, double& u) const;
  /// The four de Boor points of piece i, with the phantom B_-1 = 2B_0 - B_1 and
  /// B_n+1 = 2B_n - B_n-1 that make the ends relaxed.
  void piece(int i, Vec2& b0, Vec2& b1, Vec2& b2, Vec2& b3) const;

  Points vertices_;
  Points control_;
};

/// Offset curve ("envelope", Fig. 2.13) at `distance` m from the spline on its `side`
/// (+1 left, -1 right), with quarter-circle caps around both ends so that it surrounds the
/// visible boundary; `per_segment` samples per piece, 8 per cap.
Points envelope(const BSpline& s, double distance, double side, int per_segment);

}  // namespace vs_nav_obstacles
