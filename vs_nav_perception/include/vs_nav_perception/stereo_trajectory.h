// The stereo odometry's trajectory: base_link poses in its odom frame, with covariances,
// bridging, the held velocity and the heading source's fusion.
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <utility>

#include "vs_nav_perception/pose3.h"
#include "vs_nav_perception/pose_history.h"
#include "vs_nav_perception/stereo_odometry.h"
#include "vs_nav_perception/wheel_calibration.h"

namespace vs_nav_perception {

/// The chain of camera motions as base_link poses in the VO's own odometry frame (the
/// first pair's base_link), with velocities and covariances.
class StereoTrajectory {
 public:
  struct Params {
    double hold_time = 0.5;        ///< s an untrusted stretch keeps the last velocity; then standstill
    double velocity_noise = 0.1;   ///< m/s (and rad/s) of velocity uncertainty per √s while not trusted
    double bridge_noise = 0.05;    ///< 1σ error of a wheel-odometry increment bridging an untrusted pair, fraction of it
    bool calibrate_wheel = true;   ///< learn the wheel odometry's systematic errors from the trusted VO, correct bridges by them
    WheelCalibration::Params calibration;
    /// rad: a heading source's turn between two pairs that differs from the VO's (or the
    /// bridge's) by more is not believed: the heading goes on by the VO's turn and the
    /// source is re-anchored (a reset, a jump, a source that fell back to a bad heading); 5
    /// times this while the VO only holds its last velocity or assumes standstill
    double heading_max_gap = 0.02;
    /// (0, 1]: per pair, the heading moves this share of the way to the heading source's (a
    /// complementary filter: the VO's turns over a few pairs, the source's beyond; 1 = the
    /// source's as it is; so it is taken while the VO holds or assumes standstill)
    double heading_gain = 0.2;
    /// the robot drives on a flat floor: each of the VO's steps is taken as the floor motion
    /// it describes (its translation along the floor, its turn about the vertical), so the
    /// pose keeps z, roll and pitch at 0 and their errors do not enter the heading (as
    /// robot_localization's two_d_mode)
    bool two_d_mode = true;
  };
  struct State {
    double stamp = 0.0;
    Pose3 T_odom_base = Pose3::Identity();
    Mat6 pose_covariance = Mat6::Zero();  ///< (x y z, rotations about x y z), odom axes about the robot
    Vec6 twist = Vec6::Zero();            ///< base_link: vx vy vz wx wy wz
    Mat6 twist_covariance = Mat6::Identity();
    bool trusted = false;                 ///< this update came from a trusted fit
    bool holding = false;                 ///< ... or from the held velocity
    bool bridged = false;                 ///< ... or from the wheel odometry's increment
    bool heading_aided = false;           ///< the heading is the heading source's (else the VO's own turns since the last aided pair)
    std::string reason;
  };

  /// `T_base_cam`: the left camera (optical) in base_link. Throws std::invalid_argument
  /// with `validate`'s reasons.
  StereoTrajectory(const Pose3& T_base_cam, const Params& params);
  /// Adds one processed pair (refused pairs change nothing and return the last state).
  /// `wheel_pose`: base_link at `stamp` by the wheel odometry (in its own odom frame), when
  /// known: an untrusted pair is bridged with the wheel odometry's motion since the previous
  /// pair's (both known), else the last velocity is held for hold_time, then standstill is
  /// assumed.
  /// `heading`: base_link by a heading source whose heading drifts less than the VO's (the
  /// laser odometry's scan matching: vs_nav_obstacles' LaserOdometry), at `stamp` or shortly
  /// before, when known. The pose then takes the source's heading (its turns since it was
  /// anchored to the VO's frame), plus the VO's turn since the fix's stamp, and the VO's
  /// translation steps re-chained along it; roll and pitch stay the VO's. Without a fix (or
  /// where the source's turn since the last one disagrees with the VO's by more than
  /// heading_max_gap) the VO's own turns carry the heading, and the source is anchored again
  /// when it is back: the pose never jumps.
  const State& add(const StereoFrame& f, double stamp, const std::optional<Pose3>& wheel_pose = std::nullopt,
                   const std::optional<StampedPose3>& heading = std::nullopt);
  const State& state() const { return s_; }
  bool started() const { return started_; }
  const WheelCalibration& calibration() const { return calibration_; }

 private:
  Pose3 T_base_cam_;
  Params p_;
  State s_;
  Pose3 key_pose_ = Pose3::Identity();  ///< base_link at the key pair, odom
  Mat6 key_covariance_ = Mat6::Zero();
  bool started_ = false;
  double last_trusted_ = -1e9;
  std::optional<Pose3> last_wheel_;     ///< the wheel odometry's pose at the previous pair
  WheelCalibration calibration_;
  /// s_ from the VO's chain (vo_): its steps (on the floor in 2-D mode) after the last pose,
  /// with the heading source's heading when there is one
  void output(const Pose3& vo_before, const std::optional<StampedPose3>& heading, bool first);
  /// The VO's heading (unwrapped) at `t`, interpolated over the last pairs
  double voYawAt(double t) const;
  State vo_;                            ///< the VO's own chain (s_ in 3-D and without the heading source)
  std::deque<std::pair<double, double>> vo_yaws_;  ///< (stamp, the VO's unwrapped heading) of the last pairs
  double heading_offset_ = 0.0;         ///< rad: the source's heading + this = the pose's heading at the fix
  std::optional<std::pair<double, double>> last_fix_;  ///< (the VO's heading, the source's) at the last fix, while anchored
};

/// "" or every bad parameter, named (the wheel calibration's too).
std::string validate(const StereoTrajectory::Params& p);

}  // namespace vs_nav_perception
