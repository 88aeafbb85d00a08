#include "vs_nav_control/positioning.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <stdexcept>

namespace vs_nav_control {

std::optional<Pose2D> poseFromHomography(const Mat3& H_N, const Plane& plane, const CameraMount& mount) {
  // With the plane known in the current frame (nᵀX = d) the motion is unique and needs no
  // decomposition: X_des = Rᵀ(X_cur - t), so on the plane H_N⁻¹ ∝ M = Rᵀ (I - t nᵀ / d)
  // (1.21). For v ⊥ n, M v = Rᵀ v: two such vectors and their cross product give Rᵀ; then
  // R M n = n - t / d gives t.
  if (!H_N.allFinite() || !plane.n.allFinite() || !(plane.d > 0)) return std::nullopt;
  const Eigen::FullPivLU<Mat3> lu(H_N);
  if (!lu.isInvertible()) return std::nullopt;
  Mat3 M = lu.inverse();
  const Vec3 n = plane.n.normalized();
  Vec3 v1 = n.cross(Vec3::UnitY());
  if (v1.norm() < 1e-6) return std::nullopt;  // the plane is not seen from the side of it
  v1.normalize();
  const Vec3 v2 = n.cross(v1);
  // the scale of M: Rᵀ preserves lengths
  const double scale = 0.5 * ((M * v1).norm() + (M * v2).norm());
  if (!(scale > 1e-9)) return std::nullopt;
  M /= scale;
  Vec3 a1 = M * v1, a2 = M * v2;
  // H_N's sign is arbitrary: M n = Rᵀ (n - t/d) must point the way of Rᵀ n = a1 × a2 (the
  // desired camera is on the same side of the plane as the current one)
  if ((M * n).dot(a1.cross(a2)) < 0) {
    M = -M;
    a1 = -a1;
    a2 = -a2;
  }
  Mat3 B, A;  // Rᵀ [v1 v2 n] = [a1 a2 a1×a2]
  B << v1, v2, n;
  A << a1, a2, a1.cross(a2);
  Mat3 Rt = A * B.transpose();
  // the nearest rotation (noise)
  const Eigen::JacobiSVD<Mat3> svd(Rt, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Rt = svd.matrixU() * svd.matrixV().transpose();
  if (Rt.determinant() < 0) return std::nullopt;
  const Mat3 R = Rt.transpose();
  const Vec3 t_over_d = n - R * M * n;
  const Vec3 t = plane.d * t_over_d;
  Eigen::Isometry3d T_cur_des = Eigen::Isometry3d::Identity();
  T_cur_des.linear() = R;
  T_cur_des.translation() = t;
  const Eigen::Isometry3d T_base_cam = cameraPose(Pose2D{}, mount);
  // robot frames: T_goal_robot = T_base_cam T_des_cur T_base_cam⁻¹
  const Eigen::Isometry3d T = T_base_cam * T_cur_des.inverse() * T_base_cam.inverse();
  if (!T.matrix().allFinite()) return std::nullopt;
  return Pose2D{T.translation().x(), T.translation().y(), std::atan2(T.linear()(1, 0), T.linear()(0, 0))};
}

PositioningScheme parsePositioning(const std::string& s, bool* ok) {
  if (ok) *ok = true;
  if (s == "none") return PositioningScheme::kNone;
  if (s == "axis") return PositioningScheme::kAxis;
  if (s == "four_step") return PositioningScheme::kFourStep;
  if (s == "spherical") return PositioningScheme::kSpherical;
  if (ok) *ok = false;
  return PositioningScheme::kAxis;
}

const char* toString(PositioningScheme s) {
  switch (s) {
    case PositioningScheme::kNone: return "none";
    case PositioningScheme::kAxis: return "axis";
    case PositioningScheme::kFourStep: return "four_step";
    case PositioningScheme::kSpherical: return "spherical";
  }
  return "?";
}

std::string validate(const PositioningParams& p) {
  std::ostringstream os;
  if (!(p.k_rho > 0)) os << "k_rho must be > 0 1/s; ";
  if (!(p.v_min > 0) || !(p.v_max >= p.v_min)) os << "need 0 < v_min <= v_max (m/s); ";
  if (!(p.w_max > 0)) os << "w_max must be > 0 rad/s; ";
  if (!(p.lookahead > 0)) os << "lookahead must be > 0 m; ";
  if (!(p.max_heading > 0 && p.max_heading < M_PI / 2)) os << "max_heading must be in (0, pi/2) rad; ";
  if (!(p.k_theta > 0)) os << "k_theta must be > 0 1/s; ";
  if (!(p.backup_distance > 0) || !(p.max_backup_distance >= p.backup_distance))
    os << "need 0 < backup_distance <= max_backup_distance (m); ";
  if (p.max_backups < 0) os << "max_backups must be >= 0; ";
  if (!(p.max_backup_lateral > 0)) os << "max_backup_lateral must be > 0 m; ";
  if (!(p.lambda > 0) || !(p.k_line > 0)) os << "lambda and k_line must be > 0; ";
  if (!(p.position_tolerance > 0) || !(p.heading_tolerance > 0) || !(p.lateral_tolerance > 0) ||
      !(p.rotation_tolerance > 0))
    os << "tolerances must be > 0; ";
  if (!(p.spherical_distance > 0) || !(p.spherical_size > 0)) os << "spherical_distance and spherical_size must be > 0 m; ";
  return os.str();
}

PositioningController::PositioningController(PositioningScheme scheme, const PositioningParams& params)
    : scheme_(scheme), p_(params) {
  const auto err = validate(p_);
  if (!err.empty()) throw std::invalid_argument("bad positioning parameters: " + err);
  if (scheme_ == PositioningScheme::kSpherical) {
    spherical::SphericalParams sp;
    sp.v_max = p_.v_max;
    sp.w_max = p_.w_max;
    sp.v_constant = std::min(sp.v_constant, p_.v_max);
    // steps 1-2 whenever the lateral error exceeds half the position tolerance (step 4
    // cannot take it out); the rotation steps with the four-step scheme's gain and tolerance
    sp.lateral_tolerance = 0.5 * p_.position_tolerance;
    sp.lambda_rotation = p_.lambda;
    sp.rotation_tolerance = std::min(p_.rotation_tolerance, 0.5 * p_.heading_tolerance);
    sphere_goal_ = spherical::symmetricVirtualPoints(p_.spherical_distance, p_.spherical_size, p_.spherical_size);
    sphere_s_star_ = spherical::features(sphere_goal_);
    sphere_.emplace(sp, 0.0, 0.0);
  }
  reset();
}

void PositioningController::reset() {
  step_ = scheme_ == PositioningScheme::kFourStep ? 1 : 0;
  backups_ = 0;
  failed_ = false;
  fallback_ = false;
  settled_ = false;
  heading1_ = 0.0;  // step 1 undecided
  if (sphere_) {
    sphere_->reset();
    step_ = sphere_->step();
  }
}

HeadingWindow viewWindow(const std::vector<Vec2>& corners, double theta, double half_fov, double margin) {
  HeadingWindow w;
  if (corners.empty()) return w;
  double lo = 1e9, hi = -1e9;  // the corners' angles right of the optical axis
  for (const auto& c : corners) {
    lo = std::min(lo, std::atan(c.x()));
    hi = std::max(hi, std::atan(c.x()));
  }
  // turning left by Δ moves every angle right by Δ
  double dmin = -(half_fov - margin) - lo, dmax = (half_fov - margin) - hi;
  if (dmin > dmax) dmin = dmax = 0.5 * (dmin + dmax);  // wider than the view: centre it
  w.min = theta + dmin;
  w.max = theta + dmax;
  return w;
}

Command PositioningController::compute(const Pose2D& q, bool& done, const HeadingWindow& view) {
  const double rho = std::hypot(q.x, q.y);
  // the axis scheme's final rotation holds while ρ stays within 2 × position_tolerance (the
  // pose estimate shifts a little as the heading changes): it ends there too
  const bool final_rotation = scheme_ == PositioningScheme::kAxis && !fallback_ && step_ == 2;
  done = (rho < p_.position_tolerance || (settled_ && rho < 2 * p_.lateral_tolerance) ||
          (final_rotation && rho <= 2 * p_.position_tolerance)) &&
         std::abs(q.theta) < p_.heading_tolerance;
  if (done || failed_ || scheme_ == PositioningScheme::kNone) return Command{};
  if (sphere_) {
    // the virtual points seen from the pose estimate: any heading, the poster behind included
    bool converged = false;
    const auto pts = spherical::pointsFromRobotPose(sphere_goal_, q, 0.0, 0.0);
    Command c = sphere_->compute(pts, sphere_s_star_, q.theta, q.y, converged);
    step_ = sphere_->step();
    // step 4 cannot take out a lateral error: on the abscissa with it below
    // lateral_tolerance and the heading aligned, it is settled (as the other schemes)
    if (!converged && step_ == 4 && std::abs(q.x) < 0.5 * p_.position_tolerance) {
      if (std::abs(q.y) < p_.lateral_tolerance && std::abs(q.theta) < p_.heading_tolerance) {
        settled_ = true;
        converged = true;
      } else if (std::abs(q.y) >= p_.lateral_tolerance) {
        sphere_->restart();  // on the abscissa but beside the goal: the four steps again
        step_ = 1;
        return Command{};
      }
    }
    if (converged) {
      done = true;
      return Command{};
    }
    return c;
  }
  Command c = scheme_ == PositioningScheme::kAxis && !fallback_ ? axis(q, view) : fourStep(q);
  c.v = std::clamp(c.v, -p_.v_max, p_.v_max);
  c.w = std::clamp(c.w, -p_.w_max, p_.w_max);
  return c;
}

Command PositioningController::axis(const Pose2D& q, const HeadingWindow& view) {
  Command c;
  const double tol = p_.position_tolerance;
  if (step_ == 0 && std::abs(q.x) < 0.5 * tol) {
    // arrived on the goal's abscissa: done but for the heading, or beside the goal
    if (std::hypot(q.x, q.y) < tol) {
      step_ = 2;
    } else if (backups_ >= p_.max_backups && std::abs(q.y) < p_.lateral_tolerance) {
      // the back-ups are spent and the four steps would skip a lateral error this small
      settled_ = true;
      step_ = 2;
    } else if (std::abs(q.y) > p_.max_backup_lateral || backups_ >= p_.max_backups) {
      // too far beside the goal for a bounded-heading approach: the four steps, on
      // odometry while the turns take the poster out of view
      fallback_ = true;
      step_ = 1;
      heading1_ = 0.0;
      return fourStep(q);
    } else if (backups_ < p_.max_backups) {
      // back up far enough for the bounded heading to take the lateral error out on the
      // way back and forth
      ++backups_;
      step_ = 1;
      backup_x_ = -std::clamp(std::abs(q.y) / std::tan(std::min(p_.max_heading, 0.3)), p_.backup_distance,
                              p_.max_backup_distance);
    }
  }
  if (step_ == 2 && std::hypot(q.x, q.y) > 2 * (settled_ ? p_.lateral_tolerance : tol)) {
    step_ = 0;  // pushed off the goal
    settled_ = false;
  }
  if (step_ == 1 && q.x < backup_x_) step_ = 0;
  if (step_ == 2) {
    c.w = -p_.k_theta * q.theta;
    return c;
  }
  // the speed towards the target abscissa (the goal, or the back-up point)
  const double x_target = step_ == 1 ? backup_x_ - tol : 0.0;
  const double dx = x_target - q.x;
  const double dir = dx >= 0 ? 1.0 : -1.0;
  c.v = dir * std::clamp(p_.k_rho * std::abs(dx), p_.v_min, p_.v_max);
  // line of sight towards the axis, `lookahead` ahead along the motion, bounded heading:
  // forwards, heading -atan(y / L) steers onto y = 0; backwards, the opposite
  double heading = -dir * std::clamp(std::atan(q.y / p_.lookahead), -p_.max_heading, p_.max_heading);
  // ... within the headings that keep the poster in view
  if (view.min <= view.max) heading = std::clamp(heading, view.min, view.max);
  c.w = p_.k_theta * wrapAngle(heading - q.theta);
  return c;
}

Command PositioningController::fourStep(const Pose2D& q) {
  // §3.6.4.5: 1 face the goal's x axis, 2 drive onto it, 3 align with it, 4 drive along it
  Command c;
  if (step_ == 1) {
    // decided once on entering the step: the lateral error shifts a few mm as the robot
    // turns, and re-deciding at lateral_tolerance turned it back and forth for ever
    if (heading1_ == 0.0 && std::abs(q.y) < p_.lateral_tolerance) {
      step_ = 3;
    } else {
      if (heading1_ == 0.0) heading1_ = q.y > 0 ? -M_PI / 2 : M_PI / 2;
      const double e = wrapAngle(q.theta - heading1_);
      if (std::abs(e) < p_.rotation_tolerance) step_ = 2;
      else c.w = -p_.lambda * e;
    }
  }
  if (step_ == 2) {
    if (std::abs(q.y) < 0.2 * p_.lateral_tolerance) {
      step_ = 3;
    } else {
      // along the heading towards the axis, the distance to it as the speed
      c.v = std::clamp(p_.k_rho * std::abs(q.y), p_.v_min, p_.v_max);
      c.w = -p_.lambda * wrapAngle(q.theta - heading1_);
    }
  }
  if (step_ == 3) {
    if (std::abs(q.theta) < p_.rotation_tolerance) step_ = 4;
    else c.w = -p_.lambda * q.theta;
  }
  if (step_ == 4) {
    if (std::abs(q.x) < 0.5 * p_.position_tolerance) {
      if (std::hypot(q.x, q.y) < p_.position_tolerance) return Command{0.0, -p_.lambda * q.theta};
      if (std::abs(q.y) < p_.lateral_tolerance) {
        // step 1 would skip this lateral error: the final rotation ends here
        settled_ = true;
        return Command{0.0, -p_.lambda * q.theta};
      }
      step_ = 1;  // beside the goal: the four steps again
      heading1_ = 0.0;
      return Command{};
    }
    // the line y = 0 followed by (2.11) with χ = 0, the remaining x as the speed; moving
    // backwards the Frenet frame turns with the motion: the ordinate changes sign
    const double dir = q.x < 0 ? 1.0 : -1.0;
    const double v = dir * std::clamp(p_.k_rho * std::abs(q.x), p_.v_min, p_.v_max);
    const double alpha = q.theta, delta = dir * q.y;
    c.v = v;
    c.w = -std::abs(v) * (p_.k_line * delta + alpha + 2 * p_.k_line * std::sin(alpha));
  }
  return c;
}

}  // namespace vs_nav_control
