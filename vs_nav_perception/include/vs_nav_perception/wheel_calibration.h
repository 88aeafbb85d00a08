// The wheel odometry's systematic errors learnt from the trusted VO (for bridging).
#pragma once

#include <string>

#include "vs_nav_perception/pose3.h"

namespace vs_nav_perception {

/// The wheel odometry's systematic errors, learnt from the trusted VO, for bridging the pairs
/// the VO cannot be trusted on. A differential drive's usual model (as UMBmark's): a distance
/// scale (wheel radii), a turn scale (the wheel base) and a heading drift per metre (unequal
/// wheels):  ds = distance_scale · ds_wheel,  dθ = turn_scale · dθ_wheel + heading_drift · |ds_wheel|,
/// by least squares over the increments both saw (base_link's planar motion between pairs),
/// older ones forgotten with the time constant `memory`. A term is applied only once the
/// motion seen excites it (`min_turn` rad turned, `min_distance` m driven), within
/// ±`max_correction`; until then the wheel odometry is taken as it is.
class WheelCalibration;

/// WheelCalibration's parameters (outside the class: a default argument of its constructor).
struct WheelCalibrationParams {
  double memory = 120.0;        ///< s: time constant of forgetting
  double min_turn = 1.0;        ///< rad turned (forgetting-weighted) before turn_scale is used
  double min_distance = 2.0;    ///< m driven before distance_scale and heading_drift are used
  double max_correction = 0.1;  ///< |scale − 1| and |heading_drift| (rad/m) at most
};

class WheelCalibration {
 public:
  using Params = WheelCalibrationParams;
  /// Throws std::invalid_argument with `validate`'s reasons.
  explicit WheelCalibration(const Params& p = Params{});
  /// One increment of base_link seen by both, `dt` s after the previous one.
  void add(const Pose3& wheel, const Pose3& vo, double dt);
  /// The wheel increment corrected, as the planar arc it describes.
  Pose3 correct(const Pose3& wheel) const;
  double distanceScale() const;  ///< 1 until min_distance
  double turnScale() const;      ///< 1 until min_turn
  double headingDrift() const;   ///< rad/m, 0 until min_distance
  std::string describe() const;  ///< the three, for a log line

 private:
  /// (turn_scale, heading_drift) of the excited terms, the others at (1, 0)
  Eigen::Vector2d turnModel() const;
  Params p_;
  double dd_ = 0, dv_ = 0;                          ///< Σ ds_w², Σ ds_w ds_v
  Eigen::Matrix2d A_ = Eigen::Matrix2d::Zero();     ///< Σ x xᵀ with x = (dθ_w, |ds_w|)
  Eigen::Vector2d b_ = Eigen::Vector2d::Zero();     ///< Σ x dθ_v
  double turned_ = 0, driven_ = 0;                  ///< Σ |dθ_w|, Σ |ds_w| (forgetting-weighted)
};

/// "" or every bad parameter, named.
std::string validate(const WheelCalibrationParams& p);

/// base_link's motion along an arc on the floor: `distance` m along it (signed), heading
/// change `yaw` rad, the chord at half the heading change.
Pose3 arcMotion(double distance, double yaw);

}  // namespace vs_nav_perception
