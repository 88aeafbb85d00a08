// Laser odometry (ours): the heading from 2-D scan matching, the distance from the wheels.
// No ROS: the nodelet feeds it sensor_msgs/LaserScan and nav_msgs/Odometry.
//
// The wheel odometry's heading wanders (slip; the simulator's 0.01 rad/sqrt(rad) in turns)
// while its distance holds to a calibrated scale; a scan matched against the walls holds the
// heading but slides along a corridor. So each scan is matched (point-to-line ICP, after
// Censi's PL-ICP: every point against the line fitted to the key scan's points round its
// nearest one, found by the key scan's beam order) against a key scan from the wheel odometry's
// guess, and the fused pose takes the match's rotation and the wheels' translation. It is
// the bridge the stereo odometry uses over pairs it cannot trust (a blank wall, §B.6).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vs_nav_common/stamped_buffer.h"
#include "vs_nav_obstacles/pose2d.h"
#include "vs_nav_obstacles/scan.h"
#include "vs_nav_obstacles/types.h"

namespace vs_nav_obstacles {

struct ScanMatchParams {
  double max_correspondence = 0.2;  ///< m: a point farther than this from the key scan's nearest point has no pair
  int max_iterations = 30;          ///< Gauss-Newton iterations of one match
  int search_beams = 8;             ///< beams searched either side of the projected one for the nearest key point
  double min_paired_fraction = 0.4; ///< a match pairing fewer of the scan's points is refused
  int min_pairs = 40;               ///< ... and one with fewer pairs
  double max_rms = 0.05;            ///< m: ... and one whose point-to-line rms is larger
  double huber = 0.03;              ///< m: residuals beyond are down-weighted (outliers, corners)
};

/// Returns "" or a message naming every bad parameter.
std::string validate(const ScanMatchParams& p);

/// A scan as the matcher needs it: the points in the laser frame, in beam order, with the
/// beam index of each (gaps where readings were invalid).
struct MatchScan {
  Points points;
  std::vector<int> beam;
  double angle_min = 0.0, angle_increment = 0.0;
  int beams = 0;
};

/// The valid readings of `s` (validated: kOk or an empty result), by `converter` (its beam
/// directions cached while the geometry stays).
MatchScan matchScanOf(const ScanInput& s, ScanConverter& converter);
MatchScan matchScanOf(const ScanInput& s);

struct ScanMatch {
  bool ok = false;
  Pose2D T_key_cur;   ///< the current scan's laser frame in the key scan's
  double rms = 0.0;   ///< m, point-to-line over the pairs
  int pairs = 0;
  int iterations = 0;
  std::string reason;  ///< why not ok
};

/// Point-to-line ICP of `cur` onto `key` from `guess` (key <- cur, laser frames).
ScanMatch matchScans(const MatchScan& key, const MatchScan& cur, const Pose2D& guess, const ScanMatchParams& p);

struct LaserOdometryParams {
  ScanMatchParams match;
  double key_max_angle = 0.35;     ///< rad turned since the key scan: the current scan becomes the key
  double key_max_distance = 0.5;   ///< m driven since the key scan: ditto
  double max_heading_gap = 0.1;    ///< rad: a match whose rotation differs from the wheels' by more is refused
};

std::string validate(const LaserOdometryParams& p);

/// Fuses scans and the wheel odometry into a pose in its own frame (the first scan at the
/// wheel odometry's pose then).
class LaserOdometry {
 public:
  struct Update {
    bool matched = false;  ///< the heading came from the scan match (else the wheels')
    bool heading_from_scans = false;  ///< matched, or the first scan (the origin): the heading is the scans'
    Pose2D pose;           ///< base_link in the laser odometry's frame at the scan
    ScanMatch match;
    bool new_key = false;
    std::string reason;    ///< why the wheels' heading was used
  };

  /// `laser_in_base`: the laser's mount. Throws std::invalid_argument on bad parameters.
  LaserOdometry(const LaserOdometryParams& p, const Pose2D& laser_in_base);

  /// One scan with the wheel odometry's pose at its stamp.
  Update addScan(const ScanInput& scan, const Pose2D& wheel);
  /// The fused pose at another time: the last scan's, moved by the wheel odometry since.
  /// std::nullopt before the first scan.
  std::optional<Pose2D> poseAt(const Pose2D& wheel) const;
  bool started() const { return started_; }
  void reset();

 private:
  LaserOdometryParams p_;
  Pose2D laser_in_base_;
  ScanConverter converter_;
  bool started_ = false;
  MatchScan key_;
  Pose2D key_pose_;      ///< fused pose at the key scan
  Pose2D key_wheel_;     ///< wheel pose at the key scan
  Pose2D last_pose_;     ///< fused pose at the last scan
  Pose2D last_wheel_;    ///< wheel pose at the last scan
  Pose2D T_key_last_;    ///< the last match (laser frames), the next one's guess with the wheels' step
};

/// When the fused pose may go out as the scans' heading (/laser_odom): the last scan was
/// matched and is at most `max_scan_age` s old, not over a scan refused or dropped, nor once
/// the scans stop; `publish_unmatched` lets it out regardless.
class HeadingFreshness {
 public:
  HeadingFreshness(double max_scan_age, bool publish_unmatched)
      : max_scan_age_(max_scan_age), publish_unmatched_(publish_unmatched) {}
  /// A scan at `stamp` went through the odometry; `matched`: its heading is the scans'.
  void scanProcessed(double stamp, bool matched) {
    matched_ = matched;
    last_scan_ = stamp;
  }
  /// A scan refused or dropped: the heading is no longer the scans'.
  void scanLost() { matched_ = false; }
  void reset() { *this = HeadingFreshness(max_scan_age_, publish_unmatched_); }
  bool matched() const { return matched_; }
  /// "" when the pose at `stamp` may be published, else why not.
  std::string whyNot(double stamp) const {
    if (publish_unmatched_) return "";
    if (!matched_) return "the last scan was not matched";
    if (!(stamp - last_scan_ <= max_scan_age_)) return "no scan for max_scan_age";
    return "";
  }

 private:
  double max_scan_age_;
  bool publish_unmatched_;
  bool matched_ = false;
  double last_scan_ = -1e9;
};

/// The wheel odometry's recent poses.
using WheelPoses = vs_nav_common::StampedBuffer<Pose2D>;
/// The pose at `t`: interpolated between the two around it, or the one stamped exactly t;
/// std::nullopt outside them.
std::optional<Pose2D> poseAtStamp(const WheelPoses& poses, double t);

}  // namespace vs_nav_obstacles
