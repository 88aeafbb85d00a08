#include "vs_nav_perception/stereo_trajectory.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <vs_nav_common/pose2d.h>

namespace vs_nav_perception {

using vs_nav_common::wrapAngle;

std::string validate(const StereoTrajectory::Params& p) {
  std::ostringstream os;
  if (!(p.hold_time >= 0) || !std::isfinite(p.hold_time)) os << "hold_time must be >= 0 s; ";
  if (!(p.velocity_noise >= 0) || !std::isfinite(p.velocity_noise)) os << "velocity_noise must be >= 0 m/s; ";
  if (!(p.bridge_noise >= 0) || !std::isfinite(p.bridge_noise)) os << "bridge_noise must be >= 0; ";
  if (!(p.heading_max_gap > 0) || !std::isfinite(p.heading_max_gap)) os << "heading_max_gap must be > 0 rad and finite; ";
  if (!(p.heading_gain > 0 && p.heading_gain <= 1)) os << "heading_gain must be in (0, 1]; ";
  os << validate(p.calibration);
  return os.str();
}

StereoTrajectory::StereoTrajectory(const Pose3& T_base_cam, const Params& params)
    : T_base_cam_(T_base_cam), p_(params), calibration_(params.calibration) {
  if (!T_base_cam_.matrix().allFinite()) throw std::invalid_argument("stereo trajectory: non-finite camera mount");
  const std::string err = validate(p_);
  if (!err.empty()) throw std::invalid_argument("stereo trajectory: " + err);
}

namespace {

/// A motion of the left camera as a motion of base_link, M = T_bc C T_bc⁻¹, and the map of
/// C's perturbation (δt, δω) onto M's: δM_t = R_bc δt + [M_R p_bc]× R_bc δω, δM_ω = R_bc δω
Pose3 baseMotion(const Pose3& T_bc, const Pose3& C, Mat6* A) {
  const Pose3 M = T_bc * C * T_bc.inverse();
  if (A) {
    const Mat3 Rbc = T_bc.linear();
    A->setZero();
    A->topLeftCorner<3, 3>() = Rbc;
    A->topRightCorner<3, 3>() = skew(M.linear() * T_bc.translation()) * Rbc;
    A->bottomRightCorner<3, 3>() = Rbc;
  }
  return M;
}

/// T = T0 M with covariances in odom axes about the robot: p = p0 + R0 M_t, R = R0 M_R
Mat6 composeCovariance(const Pose3& T0, const Mat6& cov0, const Pose3& M, const Mat6& cov_M) {
  const Mat3 R = T0.linear();
  Mat6 F = Mat6::Identity();
  F.topRightCorner<3, 3>() = -skew(R * M.translation());
  Mat6 G = Mat6::Zero();
  G.topLeftCorner<3, 3>() = R;
  G.bottomRightCorner<3, 3>() = R;
  return F * cov0 * F.transpose() + G * cov_M * G.transpose();
}

Pose3 orthonormal(Pose3 T) {
  T.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  return T;
}

}  // namespace

const StereoTrajectory::State& StereoTrajectory::add(const StereoFrame& f, double stamp,
                                                     const std::optional<Pose3>& wheel_pose,
                                                     const std::optional<StampedPose3>& heading) {
  if (f.refused) return s_;
  // the wheel odometry's motion since the previous pair
  std::optional<Pose3> wheel_motion;
  const bool wheel_ok = wheel_pose && wheel_pose->matrix().allFinite();
  if (wheel_ok && last_wheel_) wheel_motion = last_wheel_->inverse() * *wheel_pose;
  last_wheel_ = wheel_ok ? wheel_pose : std::nullopt;
  if (f.first || !started_) {
    started_ = true;
    vo_ = State{};
    vo_.stamp = stamp;
    vo_.trusted = true;
    vo_.reason = f.first ? "first pair: the origin" : f.reason;
    vo_.twist_covariance = Mat6::Identity() * (p_.velocity_noise * p_.velocity_noise);
    key_pose_ = Pose3::Identity();
    key_covariance_.setZero();
    last_trusted_ = stamp;
    output(vo_.T_odom_base, heading, true);
    return s_;
  }
  const double dt = stamp - vo_.stamp;
  if (!(dt > 0)) return s_;
  const Pose3 before = vo_.T_odom_base;
  if (f.trusted) {
    // from the key pair: its pose and covariance, composed with the fit's
    Mat6 A;
    const Pose3 M = baseMotion(T_base_cam_, f.T_key_cur, &A);
    const Mat6 cov_M = A * f.motion.covariance * A.transpose();
    vo_.T_odom_base = orthonormal(key_pose_ * M);
    vo_.pose_covariance = composeCovariance(key_pose_, key_covariance_, M, cov_M);
    const Pose3 step = before.inverse() * vo_.T_odom_base;
    if (p_.calibrate_wheel && wheel_motion) calibration_.add(*wheel_motion, step, dt);
    vo_.twist.head<3>() = step.translation() / dt;
    vo_.twist.tail<3>() = logSO3(step.linear()) / dt;
    // two fits from the same key pair, their errors taken as independent
    vo_.twist_covariance = 2.0 * cov_M / (dt * dt);
    vo_.trusted = true;
    vo_.holding = vo_.bridged = false;
    vo_.reason.clear();
    last_trusted_ = stamp;
  } else if (wheel_motion) {
    // not trusted, bridged by the wheel odometry's increment
    vo_.trusted = vo_.holding = false;
    vo_.bridged = true;
    const Pose3 M = p_.calibrate_wheel ? calibration_.correct(*wheel_motion) : *wheel_motion;
    const double e = p_.bridge_noise;
    Vec6 sd;
    sd.head<3>().setConstant(e * M.translation().norm() + 1e-4);
    sd.tail<3>().setConstant(e * Eigen::AngleAxisd(M.linear()).angle() + 1e-4);
    const Mat6 cov_M = sd.cwiseAbs2().asDiagonal();
    vo_.twist.head<3>() = M.translation() / dt;
    vo_.twist.tail<3>() = logSO3(M.linear()) / dt;
    vo_.twist_covariance = cov_M / (dt * dt);
    vo_.pose_covariance = composeCovariance(before, vo_.pose_covariance, M, cov_M);
    vo_.T_odom_base = orthonormal(before * M);
    vo_.reason = f.reason + (p_.calibrate_wheel ? " (bridged by the wheel odometry: " + calibration_.describe() + ")"
                                                : " (bridged by the wheel odometry)");
  } else {
    // not trusted: the last velocity for hold_time, then standstill; never a jump
    vo_.trusted = vo_.bridged = false;
    Pose3 M = Pose3::Identity();
    if (stamp - last_trusted_ <= p_.hold_time) {
      vo_.holding = true;
      M.translation() = vo_.twist.head<3>() * dt;
      M.linear() = expSO3(vo_.twist.tail<3>() * dt);
      vo_.reason = f.reason + " (holding the last velocity)";
    } else {
      vo_.holding = false;
      vo_.twist.setZero();
      vo_.reason = f.reason + " (held longer than hold_time: standstill assumed)";
    }
    vo_.twist_covariance += Mat6::Identity() * p_.velocity_noise * p_.velocity_noise * dt;
    vo_.pose_covariance = composeCovariance(before, vo_.pose_covariance, M, vo_.twist_covariance * dt * dt);
    vo_.T_odom_base = orthonormal(before * M);
  }
  if (f.new_key) {
    key_pose_ = vo_.T_odom_base;
    key_covariance_ = vo_.pose_covariance;
  }
  vo_.stamp = stamp;
  output(before, heading, false);
  return s_;
}

namespace {

double yawOf(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)); }
Mat3 yawRotation(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }
/// (m², rad²) of z, roll and pitch in 2-D mode: the floor's, known
constexpr double kFloorVariance = 1e-9;

/// base_link's motion M on the floor: its translation along the floor, its turn about the vertical
Pose3 floorMotion(const Pose3& M) {
  Pose3 F = Pose3::Identity();
  F.translation() = Vec3(M.translation().x(), M.translation().y(), 0.0);
  F.linear() = yawRotation(yawOf(M.linear()));
  return F;
}

}  // namespace

double StereoTrajectory::voYawAt(double t) const {
  if (t <= vo_yaws_.front().first) return vo_yaws_.front().second;
  if (t >= vo_yaws_.back().first) return vo_yaws_.back().second;
  const auto after = std::upper_bound(vo_yaws_.begin(), vo_yaws_.end(), t,
                                      [](double v, const std::pair<double, double>& p) { return v < p.first; });
  const auto before = std::prev(after);
  const double u = (t - before->first) / (after->first - before->first);
  return (1 - u) * before->second + u * after->second;
}

void StereoTrajectory::output(const Pose3& vo_before, const std::optional<StampedPose3>& fix, bool first) {
  constexpr std::size_t kYawHistory = 30;  // pairs: 2 s at 15 Hz, more than a fix lags
  const Pose3& vo = vo_.T_odom_base;
  if (first) vo_yaws_.clear();
  vo_yaws_.emplace_back(vo_.stamp, vo_yaws_.empty() ? yawOf(vo.linear())
                                                     : vo_yaws_.back().second + wrapAngle(yawOf(vo.linear()) - vo_yaws_.back().second));
  if (vo_yaws_.size() > kYawHistory) vo_yaws_.pop_front();
  const bool fix_ok = fix && fix->pose.matrix().allFinite() && std::isfinite(fix->stamp) &&
                      fix->stamp >= vo_yaws_.front().first && fix->stamp <= vo_.stamp + 1e-6;
  const double source = fix_ok ? yawOf(fix->pose.linear()) : 0.0;
  // the VO's turn since the fix
  const double vo_at_fix = fix_ok ? voYawAt(fix->stamp) : 0.0;
  const double vo_since_fix = vo_yaws_.back().second - vo_at_fix;
  State out = vo_;
  out.heading_aided = false;
  if (first) {
    // the origin (the VO's); the source anchored to it
    if (fix_ok) heading_offset_ = wrapAngle(yawOf(vo.linear()) - vo_since_fix - source);
    out.heading_aided = fix_ok;
  } else {
    // the VO's step since the previous pair (base_link), on the floor in 2-D mode, after the
    // pose there
    Pose3 step = vo_before.inverse() * vo;
    if (p_.two_d_mode) step = floorMotion(step);
    const Pose3 before = s_.T_odom_base;
    out.T_odom_base = before * step;
    const double disagreement =
        fix_ok && last_fix_ ? wrapAngle(source - last_fix_->second - (vo_at_fix - last_fix_->first)) : 0.0;
    // the VO's turn is a guess while it holds the last velocity or assumes standstill: the
    // source is then checked only for jumps (5 x heading_max_gap) and taken as it is
    const bool vo_turned = vo_.trusted || vo_.bridged;
    const double gap = vo_turned ? p_.heading_max_gap : 5 * p_.heading_max_gap;
    double heading = yawOf(out.T_odom_base.linear());  // the VO's turn
    if (fix_ok && last_fix_ && std::abs(disagreement) <= gap) {
      // towards the source's heading (plus the VO's turn since its fix) by heading_gain: a
      // complementary filter, the VO's turns over a few pairs, the source's beyond
      const double target = source + heading_offset_ + vo_since_fix;
      heading += (vo_turned ? p_.heading_gain : 1.0) * wrapAngle(target - heading);
      out.heading_aided = true;
    } else if (fix_ok) {
      // the source (back, or jumped) anchored again where the pose is: no jump
      heading_offset_ = wrapAngle(heading - vo_since_fix - source);
      if (last_fix_) {
        std::ostringstream os;
        os.precision(3);
        os << "the heading source's turn differed from the VO's by " << disagreement
           << " rad (heading_max_gap): not believed, anchored again";
        out.reason = out.reason.empty() ? os.str() : out.reason + "; " + os.str();
      }
    }
    out.T_odom_base.linear() = yawRotation(wrapAngle(heading - yawOf(out.T_odom_base.linear()))) * out.T_odom_base.linear();
    out.T_odom_base = orthonormal(out.T_odom_base);
  }
  last_fix_ = fix_ok ? std::optional<std::pair<double, double>>({vo_at_fix, source}) : std::nullopt;
  // the VO's covariance turned onto the pose's axes (for the heading an upper bound when aided)
  const Mat3 Rc = yawRotation(wrapAngle(yawOf(out.T_odom_base.linear()) - yawOf(vo.linear())));
  Mat6 G = Mat6::Zero();
  G.topLeftCorner<3, 3>() = Rc;
  G.bottomRightCorner<3, 3>() = Rc;
  out.pose_covariance = G * vo_.pose_covariance * G.transpose();
  if (p_.two_d_mode) {
    // z, roll and pitch are the floor's: known
    for (const int i : {2, 3, 4}) {
      out.pose_covariance.row(i).setZero();
      out.pose_covariance.col(i).setZero();
      out.pose_covariance(i, i) = kFloorVariance;
      out.twist(i) = 0.0;
      out.twist_covariance.row(i).setZero();
      out.twist_covariance.col(i).setZero();
      out.twist_covariance(i, i) = kFloorVariance;
    }
  }
  s_ = out;
}

}  // namespace vs_nav_perception
