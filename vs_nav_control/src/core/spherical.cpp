#include "vs_nav_control/spherical.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace vs_nav_control::spherical {

const char* toString(SphereFrame f) { return f == SphereFrame::kModified ? "modified" : "conventional"; }

Mat3 sphereFromOptical(SphereFrame f) {
  if (f == SphereFrame::kConventional) return Mat3::Identity();
  // modified (Fig. 3.18): x = optical z (forward), y = −optical x (left), z = −optical y (up)
  Mat3 R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return R;
}

Vec3 projectPoint(const Vec3& P) {
  const double R = P.norm();  // (3.32)
  if (!(R > 0) || !std::isfinite(R)) return Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  return P / R;
}

Vec3 projectNormalized(double x, double y) {
  const double h = std::sqrt(x * x + y * y + 1.0);  // (3.34)
  return Vec3(x / h, y / h, 1.0 / h);
}

Angles anglesOf(const Vec3& ps) {
  // (3.33), with atan2 so that θ covers [0, π] and φ (−π, π]
  Angles a;
  a.theta = std::atan2(std::hypot(ps.x(), ps.y()), ps.z());
  a.phi = std::atan2(ps.y(), ps.x());
  return a;
}

Mat26 interaction(double theta, double phi, double R) {
  const double ct = std::cos(theta), st = std::sin(theta), cp = std::cos(phi), sp = std::sin(phi);
  Mat26 L;  // (3.35)
  L << -cp * ct / R, -sp * ct / R, st / R, sp, -cp, 0.0,  //
      sp / (R * st), -cp / (R * st), 0.0, cp * ct / st, sp * ct / st, -1.0;
  return L;
}

Mat23 planarInteraction(double theta, double phi, double R) {
  const Mat26 L = interaction(theta, phi, R);  // (3.37): columns v_x, v_y, ω_z
  Mat23 Lp;
  Lp.col(0) = L.col(0);
  Lp.col(1) = L.col(1);
  Lp.col(2) = L.col(5);
  return Lp;
}

Eigen::Matrix<double, 6, 2> robotJacobian(double t_x, double t_y) {
  Eigen::Matrix<double, 6, 2> J = Eigen::Matrix<double, 6, 2>::Zero();  // (3.38)
  J(0, 0) = 1.0;
  J(0, 1) = -t_y;
  J(1, 1) = t_x;
  J(5, 1) = 1.0;
  return J;
}

Eigen::VectorXd features(const std::vector<Vec3>& points) {
  Eigen::VectorXd s(2 * points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Angles a = anglesOf(points[i]);
    s(2 * i) = a.theta;
    s(2 * i + 1) = a.phi;
  }
  return s;
}

Eigen::MatrixXd stackedInteraction(const std::vector<Vec3>& points) {
  Eigen::MatrixXd L(2 * points.size(), 6);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Angles a = anglesOf(points[i]);
    L.block<2, 6>(2 * i, 0) = interaction(a.theta, a.phi, points[i].norm());
  }
  return L;
}

Eigen::VectorXd featureError(const Eigen::VectorXd& s, const Eigen::VectorXd& s_star) {
  Eigen::VectorXd e = s - s_star;
  // the azimuths on one branch: each within π of the first point's (a rotation of π about
  // the polar axis would otherwise split the points between +π and −π and cancel itself)
  if (e.size() < 2) return e;
  const double ref = wrapAngle(e(1));
  for (Eigen::Index i = 1; i < e.size(); i += 2) e(i) = ref + wrapAngle(e(i) - ref);
  return e;
}

namespace {
Eigen::MatrixXd pinv(const Eigen::MatrixXd& A) {
  return A.completeOrthogonalDecomposition().pseudoInverse();
}
bool usable(const std::vector<Vec3>& points) {
  if (points.empty()) return false;
  for (const auto& p : points) {
    if (!p.allFinite() || !(p.norm() > 1e-9)) return false;
    // near the polar axis φ is undefined and (3.35) grows as 1/sin θ: refuse sin θ < 1e-3
    if (std::hypot(p.x(), p.y()) < 1e-3 * p.norm()) return false;
  }
  return true;
}
}  // namespace

Vec6 cameraVelocity(const std::vector<Vec3>& points, const Eigen::VectorXd& s_star, double lambda) {
  if (!usable(points) || s_star.size() != static_cast<Eigen::Index>(2 * points.size())) return Vec6::Zero();
  const Eigen::VectorXd e = featureError(features(points), s_star);
  return -lambda * pinv(stackedInteraction(points)) * e;  // (3.6)-(3.12) on the sphere
}

Mat3 rxyz(double r, double p, double y) {
  return (Eigen::AngleAxisd(r, Vec3::UnitX()) * Eigen::AngleAxisd(p, Vec3::UnitY()) *
          Eigen::AngleAxisd(y, Vec3::UnitZ()))
      .toRotationMatrix();
}

CameraSimulation simulateCamera(const std::vector<Vec3>& world_points, const Vec3& c_start, const Mat3& R_start,
                                const Vec3& c_goal, const Mat3& R_goal, SphereFrame frame, double lambda,
                                double dt, int steps) {
  const Mat3 S = sphereFromOptical(frame);
  auto seen = [&](const Vec3& c, const Mat3& R) {
    std::vector<Vec3> pts;
    for (const auto& w : world_points) pts.push_back(S * (R.transpose() * (w - c)));
    return pts;
  };
  const Eigen::VectorXd s_star = features(seen(c_goal, R_goal));
  Vec3 c = c_start;
  Mat3 R = R_start;
  CameraSimulation run;
  for (int k = 0; k < steps; ++k) {
    const auto pts = seen(c, R);
    const Eigen::VectorXd s = features(pts);
    run.features.push_back(s);
    run.errors.push_back(featureError(s, s_star));
    run.positions.push_back(c);
    const Vec6 t_s = cameraVelocity(pts, s_star, lambda);
    Vec6 t_o;  // back to the optical frame
    t_o.head<3>() = S.transpose() * t_s.head<3>();
    t_o.tail<3>() = S.transpose() * t_s.tail<3>();
    run.twists.push_back(t_o);
    // the twist is in the camera frame
    c += R * t_o.head<3>() * dt;
    const double a = t_o.tail<3>().norm() * dt;
    if (a > 0) R = R * Eigen::AngleAxisd(a, t_o.tail<3>().normalized()).toRotationMatrix();
  }
  return run;
}

std::vector<Vec3> symmetricVirtualPoints(double distance, double a, double b) {
  // TL TR BR BL seen from the goal camera (modified frame: y left, z up)
  return {Vec3(distance, a, b), Vec3(distance, -a, b), Vec3(distance, -a, -b), Vec3(distance, a, -b)};
}

std::vector<Vec3> pointsFromRobotPose(const std::vector<Vec3>& goal_points, const Pose2D& robot, double t_x,
                                      double t_y) {
  // the goal camera sits at (t_x, t_y) of the goal's base frame; the current one at
  // (t_x, t_y) of the robot's. Both look along their base's x (modified frames, z up).
  const double c = std::cos(robot.theta), s = std::sin(robot.theta);
  const double cx = robot.x + c * t_x - s * t_y, cy = robot.y + s * t_x + c * t_y;
  std::vector<Vec3> out;
  out.reserve(goal_points.size());
  for (const auto& g : goal_points) {
    const double gx = g.x() + t_x, gy = g.y() + t_y;  // in the goal's base frame
    const double dx = gx - cx, dy = gy - cy;
    out.emplace_back(c * dx + s * dy, -s * dx + c * dy, g.z());
  }
  return out;
}

SphericalLaw sphericalLawFromString(const std::string& s, bool* ok) {
  if (ok) *ok = true;
  if (s == "constant_v") return SphericalLaw::kConstantV;
  if (s == "error_scaling") return SphericalLaw::kErrorScaling;
  if (s == "velocity_scaling") return SphericalLaw::kVelocityScaling;
  if (ok) *ok = false;
  return SphericalLaw::kVelocityScaling;
}

const char* toString(SphericalLaw l) {
  switch (l) {
    case SphericalLaw::kConstantV: return "constant_v";
    case SphericalLaw::kErrorScaling: return "error_scaling";
    case SphericalLaw::kVelocityScaling: return "velocity_scaling";
  }
  return "?";
}

std::string validate(const SphericalParams& p) {
  std::ostringstream os;
  for (double g : {p.lambda, p.lambda_theta, p.lambda_phi, p.lambda_v, p.lambda_w, p.lambda_rotation,
                   p.lambda_translation, p.lambda_final})
    if (!(g > 0) || !std::isfinite(g)) {
      os << "every gain must be > 0; ";
      break;
    }
  if (!(p.v_max > 0) || !(p.w_max > 0)) os << "v_max and w_max must be > 0; ";
  if (!(std::abs(p.v_constant) <= p.v_max)) os << "|v_constant| must be <= v_max; ";
  if (!(p.lateral_tolerance > 0) || !(p.rotation_tolerance > 0) || !(p.phi_tolerance > 0) ||
      !(p.feature_tolerance > 0))
    os << "tolerances must be > 0; ";
  return os.str();
}

namespace {
Command bounded(double v, double w, const SphericalParams& p) {
  if (!std::isfinite(v) || !std::isfinite(w)) return Command{};
  return Command{std::clamp(v, -p.v_max, p.v_max), std::clamp(w, -p.w_max, p.w_max)};
}
}  // namespace

Command robotCommand(SphericalLaw law, const std::vector<Vec3>& points, const Eigen::VectorXd& s_star, double t_x,
                     double t_y, const SphericalParams& p) {
  if (!usable(points) || s_star.size() != static_cast<Eigen::Index>(2 * points.size())) return Command{};
  const Eigen::VectorXd e = featureError(features(points), s_star);
  const Eigen::MatrixXd LJ = stackedInteraction(points) * robotJacobian(t_x, t_y);  // (3.41)
  switch (law) {
    case SphericalLaw::kConstantV: {
      // (3.12) with v fixed: ė = L J_v v + L J_ω ω = −λ e for ω in the least-squares sense
      const Eigen::VectorXd Lv = LJ.col(0), Lw = LJ.col(1);
      const double w = -Lw.dot(p.lambda * e + Lv * p.v_constant) / std::max(1e-12, Lw.squaredNorm());
      return bounded(p.v_constant, w, p);
    }
    case SphericalLaw::kErrorScaling: {
      Eigen::VectorXd lam(e.size());
      for (Eigen::Index i = 0; i < e.size(); ++i) lam(i) = i % 2 == 0 ? p.lambda_theta : p.lambda_phi;
      const Eigen::Vector2d u = -pinv(LJ) * lam.asDiagonal() * e;  // (3.42)
      return bounded(u(0), u(1), p);
    }
    case SphericalLaw::kVelocityScaling: {
      const Eigen::Vector2d u = pinv(LJ) * e;  // (3.43)
      return bounded(-p.lambda_v * u(0), -p.lambda_w * u(1), p);
    }
  }
  return Command{};
}

SwitchingScheme::SwitchingScheme(const SphericalParams& p, double t_x, double t_y) : p_(p), t_x_(t_x), t_y_(t_y) {
  const auto err = validate(p_);
  if (!err.empty()) throw std::invalid_argument("bad spherical parameters: " + err);
  reset();
}

void SwitchingScheme::reset() { step_ = 1; }

Command SwitchingScheme::compute(const std::vector<Vec3>& points, const Eigen::VectorXd& s_star, double heading,
                                 double lateral, bool& done) {
  done = false;
  if (!usable(points) || s_star.size() != static_cast<Eigen::Index>(2 * points.size())) return Command{};
  if (step_ == 1) {
    if (std::abs(lateral) < p_.lateral_tolerance) {
      step_ = 3;  // already on the axis (the thesis's σ region)
    } else {
      side_ = lateral > 0 ? 1.0 : -1.0;
      // (3.45): face the goal's x axis, heading ∓π/2; (3.46) on uθ_z = the heading
      const double target = -side_ * M_PI / 2;
      const double e = wrapAngle(heading - target);
      if (std::abs(e) < p_.rotation_tolerance) step_ = 2;
      else return bounded(0.0, -p_.lambda_rotation * e, p_);
    }
  }
  if (step_ == 2) {
    // (3.47)-(3.49): straight on until the poster's centre is abeam (φ_g = ±π/2): the
    // camera is then on the goal's axis
    Vec3 centre = Vec3::Zero();
    for (const auto& q : points) centre += q;
    centre /= static_cast<double>(points.size());
    const Angles g = anglesOf(centre);
    const double phi_star = side_ * M_PI / 2;  // facing -y from the left, the poster (at +x) is on the left
    const double e = wrapAngle(g.phi - phi_star);
    if (std::abs(e) < p_.phi_tolerance) {
      step_ = 3;
    } else {
      // the φ row of (3.49) for the robot's forward motion (J_v of (3.38))
      const double Lv = interaction(g.theta, g.phi, centre.norm())(1, 0);
      const double v = std::abs(Lv) > 1e-9 ? -p_.lambda_translation * e / Lv : 0.0;
      // keep the heading while driving (the rotation of step 1 is not re-done)
      const double target = -side_ * M_PI / 2;
      return bounded(v, -p_.lambda_rotation * wrapAngle(heading - target), p_);
    }
  }
  if (step_ == 3) {
    if (std::abs(heading) < p_.rotation_tolerance) step_ = 4;
    else return bounded(0.0, -p_.lambda_rotation * wrapAngle(heading), p_);
  }
  // step 4: (3.12) on the sphere along the axis
  const Eigen::VectorXd e = featureError(features(points), s_star);
  if (std::sqrt(e.squaredNorm() / e.size()) < p_.feature_tolerance) {
    done = true;
    return Command{};
  }
  const Eigen::MatrixXd LJ = stackedInteraction(points) * robotJacobian(t_x_, t_y_);
  const Eigen::Vector2d u = -p_.lambda_final * pinv(LJ) * e;
  return bounded(u(0), u(1), p_);
}

}  // namespace vs_nav_control::spherical
