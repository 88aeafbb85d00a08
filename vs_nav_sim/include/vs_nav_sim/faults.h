// Sensor faults on a schedule (issue 22): what a robot's drivers and links do wrong. The
// simulator node asks, for each message it is about to publish, whether it is dropped, how
// late it goes out and how it is corrupted. No ROS.
//
// A fault is written SENSOR[:KIND[=VALUE]][@START][+DURATION] (s of sim time; no +DURATION:
// for good):
//   camera@9                 the camera silent from 9 s (KIND silent, the default)
//   laser:silent@9+2         the laser silent for 2 s
//   camera:drop=0.3@0        each image dropped with probability 0.3
//   camera:delay=0.15@0      every image published 0.15 s late (stamped when taken)
//   laser:delay=0.3@0        every scan 0.3 s late
//   laser:outliers=0.2@10+1  20 % of the beams random ranges, for 1 s
//   odom:jump@12             the odometry reset: its pose jumps to zero and goes on from there
//   odom:freeze@12+3         the odometry's pose frozen (its twist zero) for 3 s
//   camera:resize=0.5@10     camera_info says a size 0.5 times the image's (a driver changing mode)
// SENSOR: camera, stereo, laser, odom.
#pragma once

#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "vs_nav_common/unicycle.h"
#include "vs_nav_sim/types.h"

namespace vs_nav_sim {

using vs_nav_common::Twist2D;

enum class FaultKind { kSilent, kDrop, kDelay, kOutliers, kJump, kFreeze, kResize };

struct Fault {
  std::string sensor;  ///< camera, stereo, laser, odom
  FaultKind kind = FaultKind::kSilent;
  double start = 0.0;  ///< s of sim time
  double duration = std::numeric_limits<double>::infinity();  ///< s
  double value = 0.0;  ///< drop: probability; delay: s; outliers: fraction of beams; resize: factor
  bool activeAt(double t) const { return t >= start && t < start + duration; }
};

/// Parses the text above; throws std::invalid_argument saying what is wrong with it.
Fault parseFault(const std::string& text);
std::string toString(const Fault& f);
const char* toString(FaultKind k);

class FaultSchedule {
 public:
  explicit FaultSchedule(std::uint32_t seed = 1) : rng_(seed) {}
  void add(const Fault& f) { faults_.push_back(f); }
  const std::vector<Fault>& faults() const { return faults_; }

  /// The message of `sensor` taken at t (s) is not published: silent, or drop's draw.
  bool dropped(const std::string& sensor, double t);
  /// s it is held back (0: at once)
  double delay(const std::string& sensor, double t) const;
  /// Laser outliers at t: that fraction of the beams, at random, replaced by random ranges
  /// in [range_min, range_max]. Returns how many.
  int corruptScan(double t, std::vector<float>& ranges, float range_min, float range_max);
  /// The odometry to publish for `odom` (the wheels' own) at t: a jump re-origins it where
  /// it was at the jump (for good); a freeze holds the pose at its start and zeroes the twist.
  Pose2D odometry(double t, const Pose2D& odom, Twist2D& twist);
  /// camera_info's size as a factor of the image's (1: as the image)
  double infoScale(double t) const;

 private:
  std::vector<Fault> faults_;
  std::mt19937 rng_;
  // odom:jump: the origin the published odometry is measured from once a jump has happened
  std::vector<bool> jumped_;
  Pose2D origin_{0, 0, 0};
  bool have_origin_ = false;
  // odom:freeze: the pose held
  Pose2D frozen_{0, 0, 0};
  int frozen_by_ = -1;
};

}  // namespace vs_nav_sim
