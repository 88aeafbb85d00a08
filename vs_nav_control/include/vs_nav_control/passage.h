// A passage (ours, issue 21): a door or any gap between the ends of two obstacles that the
// robot fits through but the envelope avoidance of §2.4 does not — narrower than 2 d0, the
// avoidance of one edge keeps d0 from it and meets the other. Where the way ahead crosses
// one, the goal-driven motion is replaced by following the passage's centre line through it,
// whose roll-out is clear, so no avoidance starts on either edge (the model-free check the
// thesis suggests where the convex-chain model is ambiguous). No ROS.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vs_nav_control/avoidance_supervisor.h"
#include "vs_nav_control/types.h"

namespace vs_nav_control {

struct PassageParams {
  bool enabled = true;
  double min_width = 0.7;      ///< m between the edges: narrower is no way through (2 (robot radius + margin) + 0.1)
  double max_width = 1.0;      ///< m: wider, the envelope avoidance passes it (2 d0)
  double look_ahead = 3.0;     ///< m: a passage this far ahead along the way is taken
  double station = 0.1;        ///< m between the stations along the way where its free width is measured
  double lead = 0.6;           ///< m: the pursuit point on the centre line, ahead of the robot's projection
  double speed = 0.2;          ///< m/s through it
  double turn_gain = 1.5;      ///< 1/s
  double w_max = 0.8;          ///< rad/s
  double beyond = 0.5;         ///< m past its line, the passage is done
  double clearance = 0.05;     ///< m beyond the robot's radius its roll-out must keep from every laser point
};

std::string validate(const PassageParams& p);

struct Passage {
  Vec2 a, b;       ///< its edges, odom
  Vec2 centre() const { return (a + b) / 2; }
  double width() const { return (b - a).norm(); }
  /// unit normal, pointing the way the robot crosses it (set by findPassage)
  Vec2 normal = Vec2::UnitX();
};

/// The passage that the straight way from `from` to `towards` crosses within look_ahead:
/// station by station along it (every `station` m), the nearest laser point on its left and
/// on its right; where the free width between them is narrowest, if it lies within
/// min_width..max_width, those two points are its edges. None when the way is wider
/// everywhere, has no point on one side, or is narrower than min_width somewhere (no way
/// through: the avoidance's case).
std::optional<Passage> findPassage(const vs_nav_obstacles::Points& points, const Vec2& from, const Vec2& towards,
                                   const PassageParams& p);

/// Following its centre line from `q` (odom): pursuit of the point `lead` m beyond q's
/// projection on the line, at `speed` as the heading allows.
Command passageCommand(const Pose2D& q, const Passage& s, const PassageParams& p);

/// `q` is `beyond` m past the passage's line.
bool passed(const Pose2D& q, const Passage& s, const PassageParams& p);

}  // namespace vs_nav_control
