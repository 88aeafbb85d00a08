#include "vs_nav_control/visual_servo.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

namespace vs_nav_control {

Eigen::Matrix<double, 2, 6> pointInteraction(double x, double y, double Z) {
  // (3.10), the interaction matrix of ViSP's vpFeaturePoint (test_laws checks they agree),
  // written out: vpFeaturePoint allocates, and the control cycle must stay within 20 µs
  Eigen::Matrix<double, 2, 6> L;
  const double iz = 1.0 / Z;
  L << -iz, 0, x * iz, x * y, -(1 + x * x), y,  //
      0, -iz, y * iz, 1 + y * y, -x * y, -x;
  return L;
}

namespace {

double area(const std::vector<Vec2>& q) {
  double a = 0;
  for (std::size_t i = 0; i < q.size(); ++i) a += q[i].x() * q[(i + 1) % q.size()].y() - q[(i + 1) % q.size()].x() * q[i].y();
  return std::abs(a) / 2;
}

Vec2 centroid(const std::vector<Vec2>& x) {
  Vec2 g = Vec2::Zero();
  for (const auto& p : x) g += p;
  return g / double(std::max<std::size_t>(1, x.size()));
}

}  // namespace

GoalLaw parseGoalLaw(const std::string& s, bool* ok) {
  if (ok) *ok = true;
  if (s == "IJP") return GoalLaw::kIJP;
  if (s == "IJPU") return GoalLaw::kIJPU;
  if (s == "IJC") return GoalLaw::kIJC;
  if (s == "IJCU") return GoalLaw::kIJCU;
  if (s == "PBVS") return GoalLaw::kPBVS;
  if (s == "HVS" || s == "2.5D") return GoalLaw::kHVS;
  if (ok) *ok = false;
  return GoalLaw::kIJP;
}

const char* toString(GoalLaw l) {
  switch (l) {
    case GoalLaw::kIJP: return "IJP";
    case GoalLaw::kIJPU: return "IJPU";
    case GoalLaw::kIJC: return "IJC";
    case GoalLaw::kIJCU: return "IJCU";
    case GoalLaw::kPBVS: return "PBVS";
    case GoalLaw::kHVS: return "HVS";
  }
  return "?";
}

std::string validate(const ServoParams& p) {
  std::ostringstream os;
  if (!(p.lambda > 0)) os << "lambda must be > 0; ";
  if (!(p.v_max > 0)) os << "v_max must be > 0; ";
  if (!(p.e_ref > 0)) os << "e_ref must be > 0; ";
  if (!(p.z_bar > 0)) os << "z_bar must be > 0 m; ";
  if (!(p.w_max > 0)) os << "w_max must be > 0; ";
  return os.str();
}

std::vector<double> depthsOnPlane(const std::vector<Vec2>& x, const Plane& p) {
  std::vector<double> Z;
  for (const auto& q : x) {
    const double den = p.n.dot(Vec3(q.x(), q.y(), 1.0));
    Z.push_back(den > 1e-9 ? p.d / den : std::numeric_limits<double>::quiet_NaN());
  }
  return Z;
}

GoalDrivenController::GoalDrivenController(const DesiredFeatures& desired, const CameraMount& mount,
                                           const ServoParams& params)
    : desired_(desired), mount_(mount), params_(params), J_(robotJacobian(mount)) {
  const auto err = validate(params_);
  if (!err.empty()) throw std::invalid_argument("bad servo parameters: " + err);
  if (desired_.x.size() < 1) throw std::invalid_argument("no desired features");
}

double GoalDrivenController::error(const VisualState& s) const {
  if (s.x.size() != desired_.x.size()) return std::numeric_limits<double>::infinity();
  double e2 = 0;
  for (std::size_t i = 0; i < s.x.size(); ++i) e2 += (s.x[i] - desired_.x[i]).squaredNorm();
  return std::sqrt(e2);
}

double GoalDrivenController::imageScale(const std::vector<Vec2>& corners) const {
  const double a = area(corners), a_star = area(desired_.x);
  if (!(a > 0) || !(a_star > 0) || !std::isfinite(a)) return 0.0;
  return std::sqrt(a / a_star);
}

double GoalDrivenController::direction(const VisualState& s) const {
  // forward while the poster looks smaller than at the goal. Its area says so only while
  // it is roughly ahead: corners estimated far out of the view (beyond 45°) project onto a
  // huge quadrilateral that is no sign of being too close (it backed the robot away from
  // an obstacle it was going round)
  for (const auto& x : s.x)
    if (!(std::abs(x.x()) < 1.0 && std::abs(x.y()) < 1.0)) return 1.0;
  return area(s.x) <= area(desired_.x) ? 1.0 : -1.0;
}

double GoalDrivenController::linearVelocity(double e) const {
  return params_.profiled ? params_.v_max * std::tanh(e / params_.e_ref) : params_.v_max;
}

double GoalDrivenController::omegaFor(const Eigen::VectorXd& e, const Eigen::VectorXd& L_v, const Eigen::VectorXd& L_w,
                                      double v, double lambda) {
  // (3.12): w = -L_w⁺ (λ e + L_v v); L_w is a column, so L_w⁺ = L_wᵀ / (L_wᵀ L_w)
  const double n = L_w.squaredNorm();
  if (n < 1e-12) return 0.0;
  return -L_w.dot(lambda * e + L_v * v) / n;
}

Command GoalDrivenController::compute(const VisualState& s) const {
  switch (params_.law) {
    case GoalLaw::kIJP: return ibvs(s, false, false);
    case GoalLaw::kIJPU: return ibvs(s, false, true);
    case GoalLaw::kIJC: return ibvs(s, true, false);
    case GoalLaw::kIJCU: return ibvs(s, true, true);
    case GoalLaw::kPBVS: return pbvs(s);
    case GoalLaw::kHVS: return hvs(s);
  }
  return Command{};
}

Command GoalDrivenController::ibvs(const VisualState& s, bool centroid_law, bool uniform) const {
  Command c;
  const std::size_t n = s.x.size();
  if (n != desired_.x.size() || n == 0) return c;
  std::vector<double> Z(n, params_.z_bar);
  if (!uniform && s.Z.size() == n)
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(s.Z[i]) && s.Z[i] > 0.05) Z[i] = s.Z[i];
  const double v = direction(s) * linearVelocity(error(s));
  if (centroid_law) {
    // (3.16)-(3.18): the centroid and the mean of the points' interaction rows
    Eigen::VectorXd e(2), Lv = Eigen::VectorXd::Zero(2), Lw = Eigen::VectorXd::Zero(2);
    e << centroid(s.x) - centroid(desired_.x);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Matrix<double, 2, 2> LJ = pointInteraction(s.x[i].x(), s.x[i].y(), Z[i]) * J_;
      Lv += LJ.col(0) / double(n);
      Lw += LJ.col(1) / double(n);
    }
    c.v = v;
    c.w = omegaFor(e, Lv, Lw, v, params_.lambda);
  } else {
    // (3.12)-(3.15): the stacked points
    Eigen::VectorXd e(2 * n), Lv(2 * n), Lw(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
      e.segment<2>(2 * i) = s.x[i] - desired_.x[i];
      const Eigen::Matrix<double, 2, 2> LJ = pointInteraction(s.x[i].x(), s.x[i].y(), Z[i]) * J_;
      Lv.segment<2>(2 * i) = LJ.col(0);
      Lw.segment<2>(2 * i) = LJ.col(1);
    }
    c.v = v;
    c.w = omegaFor(e, Lv, Lw, v, params_.lambda);
  }
  c.w = std::clamp(c.w, -params_.w_max, params_.w_max);
  return c;
}

std::optional<HomographyMotion> motionFromHomography(const Mat3& H_N, const std::optional<Plane>& plane) {
  cv::Mat H(3, 3, CV_64F), I = cv::Mat::eye(3, 3, CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) H.at<double>(i, j) = H_N(i, j);
  // a pure rotation (t = 0) leaves the plane undetermined: H_N itself is R
  Eigen::JacobiSVD<Mat3> svd(H_N);
  const Vec3 sv = svd.singularValues();
  if (sv(1) > 1e-9 && (sv(0) - sv(2)) / sv(1) < 1e-6) {
    HomographyMotion m;
    m.R = H_N / sv(1);
    if (m.R.determinant() < 0) m.R = -m.R;
    m.t_over_d.setZero();
    m.n_desired = plane ? Vec3(m.R.transpose() * plane->n) : Vec3::UnitZ();
    return m;
  }
  std::vector<cv::Mat> Rs, ts, ns;
  try {
    cv::decomposeHomographyMat(H, I, Rs, ts, ns);
  } catch (const cv::Exception&) {
    return std::nullopt;
  }
  std::optional<HomographyMotion> best;
  double best_score = 1e9;
  for (std::size_t k = 0; k < Rs.size(); ++k) {
    HomographyMotion m;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) m.R(i, j) = Rs[k].at<double>(i, j);
      m.t_over_d(i) = ts[k].at<double>(i);
      m.n_desired(i) = ns[k].at<double>(i);
    }
    if (m.n_desired.z() <= 0 || std::abs(m.n_desired.y()) > 0.3) continue;  // facing, vertical
    // with the current plane, the one it rotates into; without, the prior that the robot
    // faces the poster at the goal (n_desired near the optical axis)
    const double score = plane ? (m.R * m.n_desired - plane->n).norm() : (m.n_desired - Vec3::UnitZ()).norm();
    if (score < best_score) best_score = score, best = m;
  }
  return best;
}

Command GoalDrivenController::pbvs(const VisualState& s) const {
  Command c;
  const auto m = motionFromHomography(s.H_N, s.plane);
  if (!m) return c;
  // (3.21): the heading error is the rotation about the camera's vertical axis; R maps the
  // goal camera's frame to the current one, R = R_y(θ - θ*) (the robot turning left turns
  // the camera by -w about its downward y axis)
  const double dtheta = std::atan2(m->R(0, 2), m->R(0, 0));
  c.w = std::clamp(-params_.lambda * dtheta, -params_.w_max, params_.w_max);
  c.v = direction(s) * linearVelocity(error(s));
  return c;
}

Command GoalDrivenController::hvs(const VisualState& s) const {
  Command c;
  const std::size_t n = s.x.size();
  if (n != desired_.x.size() || n == 0) return c;
  const auto m = motionFromHomography(s.H_N, s.plane);
  if (!m) return c;
  // (3.22)-(3.23): the centroid's extended coordinates (x, y, log Z/Z*) and θu
  const Vec2 g = centroid(s.x), g_star = centroid(desired_.x);
  double Z_star = params_.z_bar;
  if (desired_.Z.size() == n) {
    Z_star = 0;
    for (double z : desired_.Z) Z_star += z / n;
  }
  // Z/Z* of the centroid from the Euclidean homography (the middle singular value is 1, 1.26)
  Eigen::JacobiSVD<Mat3> svd(s.H_N);
  const Mat3 H = s.H_N / svd.singularValues()(1);
  const double rho = (H * Vec3(g_star.x(), g_star.y(), 1.0)).z();
  if (!(rho > 1e-6)) return c;
  const Eigen::AngleAxisd aa(m->R);
  const Vec3 theta_u = aa.angle() * aa.axis();
  // e: x, log ρ_Z and θu_y — what a unicycle can act on
  Eigen::Vector3d e(g.x() - g_star.x(), std::log(rho), theta_u.y());
  // (3.24)-(3.26), the rows of those features, in the sign convention of (3.10) (ViSP's):
  // the thesis's (3.25) carries the opposite sign of the translational part
  Eigen::Matrix<double, 3, 6> L = Eigen::Matrix<double, 3, 6>::Zero();
  const double x = g.x(), y = g.y(), k = 1.0 / (Z_star * rho);
  L.block<1, 3>(0, 0) << k * -1, 0, k * x;         // L_v row of x
  L.block<1, 3>(0, 3) << x * y, -(1 + x * x), y;   // L_w row of x
  L.block<1, 3>(1, 0) << 0, 0, k * -1;             // L_v row of log ρ
  L.block<1, 3>(1, 3) << -y, x, 0;                 // L_w row of log ρ
  L(2, 4) = -1.0;  // θu_y of R = R_y(θ - θ*) grows with the robot's w, i.e. with -ω_y
  const Eigen::Matrix<double, 3, 2> LJ = L * J_;
  const Eigen::Vector2d u = -params_.lambda * LJ.completeOrthogonalDecomposition().solve(e);
  c.v = std::clamp(u(0), -params_.v_max, params_.v_max);
  c.w = std::clamp(u(1), -params_.w_max, params_.w_max);
  return c;
}

}  // namespace vs_nav_control
