// Spherical image-based visual servoing (thesis §3.6, Appendix C): the unified spherical
// projection of points, the spherical coordinates (θ, φ), their interaction matrix, the
// planar-motion reduction, the robot Jacobian, the mobile-robot control laws and the
// four-step switching scheme, on symmetric virtual features. Points may lie anywhere
// around the camera, behind the image plane included, where the perspective model is
// ambiguous or infinite (Fig. 3.14). No ROS.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "vs_nav_control/types.h"

namespace vs_nav_control::spherical {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat26 = Eigen::Matrix<double, 2, 6>;
using Mat23 = Eigen::Matrix<double, 2, 3>;

/// The sphere's frame. Conventional (Fig. 3.16): the camera's optical frame, z along the
/// optical axis (x right, y down). Modified (Fig. 3.18): x along the optical axis, y left,
/// z up — the polar axis is vertical, so a planar robot's rotation moves φ alone.
enum class SphereFrame { kConventional, kModified };
const char* toString(SphereFrame f);

/// Rotation taking optical-frame coordinates (x right, y down, z forward) into the sphere's.
Mat3 sphereFromOptical(SphereFrame f);

/// (3.32): the point's projection on the unit sphere, P / |P|. P must not be the centre.
Vec3 projectPoint(const Vec3& P);
/// (3.34): the spherical projection of a perspective normalized point (x, y, 1), in the
/// optical frame (only points in front of the camera have one).
Vec3 projectNormalized(double x, double y);

struct Angles {
  double theta = 0.0;  ///< polar angle from the sphere's z axis, [0, π]
  double phi = 0.0;    ///< azimuth from its x axis, (−π, π]
};
/// (3.33) of a point on the unit sphere (or any nonzero vector).
Angles anglesOf(const Vec3& ps);

/// (3.35): d(θ, φ)/dt = L (v, ω) for a static point at distance R, the camera's twist
/// expressed in the sphere's frame. Singular at θ = 0 or π (φ undefined).
Mat26 interaction(double theta, double phi, double R);
/// (3.37): the columns of (3.35) for (v_x, v_y, ω_z) — planar motion in the modified frame.
Mat23 planarInteraction(double theta, double phi, double R);
/// (3.38): the camera's twist (modified frame, 6) from the robot's (v, ω), the camera at
/// (t_x, t_y) in base_link looking forward.
Eigen::Matrix<double, 6, 2> robotJacobian(double t_x, double t_y);

/// The features (θ_1, φ_1, …) of points given in the sphere's frame, and (3.35) stacked.
Eigen::VectorXd features(const std::vector<Vec3>& points);
Eigen::MatrixXd stackedInteraction(const std::vector<Vec3>& points);
/// s − s*, the φ differences wrapped (the azimuth is periodic: Fig. C.3) onto one branch:
/// the first in (−π, π], the others within π of it.
Eigen::VectorXd featureError(const Eigen::VectorXd& s, const Eigen::VectorXd& s_star);

/// 6-DOF IBVS (3.6) on the sphere: the camera twist (sphere frame) −λ L⁺ e.
Vec6 cameraVelocity(const std::vector<Vec3>& points, const Eigen::VectorXd& s_star, double lambda);

/// A free-flying camera servoed by cameraVelocity on world points (Appendix C, Fig.
/// 3.19–3.23): pose (c, R) of the camera in the world (R: optical axes), integrated with
/// the twist for `steps` of `dt` s.
struct CameraSimulation {
  std::vector<Eigen::VectorXd> errors;   ///< e per step
  std::vector<Vec6> twists;              ///< (v, ω) per step, in the optical frame
  std::vector<Vec3> positions;           ///< camera centre per step, world
  std::vector<Eigen::VectorXd> features; ///< s per step
};
CameraSimulation simulateCamera(const std::vector<Vec3>& world_points, const Vec3& c_start, const Mat3& R_start,
                                const Vec3& c_goal, const Mat3& R_goal, SphereFrame frame, double lambda,
                                double dt, int steps);
/// ViSP's roll-pitch-yaw convention (vpRxyzVector): R = Rx(r) Ry(p) Rz(y).
Mat3 rxyz(double r, double p, double y);

/// End of §3.6.3.2: four virtual points symmetric about the goal's optical axis on the
/// poster's plane, half sizes a (horizontal) and b (vertical), in the goal camera's
/// modified frame: the poster plane is vertical at `distance` ahead.
std::vector<Vec3> symmetricVirtualPoints(double distance, double a, double b);
/// Points of the goal camera's modified frame seen from a robot at `robot` (x, y, yaw in
/// the goal frame, base_link) with the camera at (t_x, t_y) in base_link: the current
/// camera's modified frame. Any point, behind the camera included.
std::vector<Vec3> pointsFromRobotPose(const std::vector<Vec3>& goal_points, const Pose2D& robot, double t_x,
                                      double t_y);

/// §3.6.4 control laws of the robot (v, ω) on spherical features in the modified frame.
enum class SphericalLaw {
  kConstantV,        ///< §3.6.4.2: v fixed, ω = −(L J_ω)⁺ (λ e + L J_v v)
  kErrorScaling,     ///< (3.39)–(3.42): −(L J)⁺ Λ e, Λ = diag(λ_θ, λ_φ, …)
  kVelocityScaling,  ///< (3.43): −diag(λ_v, λ_ω) (L J)⁺ e
};
SphericalLaw sphericalLawFromString(const std::string& s, bool* ok = nullptr);
const char* toString(SphericalLaw l);

struct SphericalParams {
  double lambda = 0.1;           ///< 1/s, §3.6.4.2 and the 4th switching step
  double v_constant = 0.3;       ///< m/s, §3.6.4.2
  double lambda_theta = 0.01;    ///< 1/s, (3.39) (the thesis's values)
  double lambda_phi = 0.1;       ///< 1/s
  double lambda_v = 0.03;        ///< (3.43)
  double lambda_w = 0.1;
  // the four-step switching scheme (§3.6.4.5)
  double lambda_rotation = 0.8;  ///< 1/s, steps 1 and 3 (3.46)
  double lambda_translation = 0.5;  ///< 1/s, step 2 (3.48)
  double lambda_final = 0.6;     ///< 1/s, step 4 (3.12) on the features
  double lateral_tolerance = 0.005;  ///< m: steps 1–2 only when the robot is farther beside the goal's axis
                                    ///< (the thesis's σ test, as a distance: step 4 cannot remove a lateral error)
  double rotation_tolerance = 0.005;  ///< rad, end of steps 1 and 3
  double phi_tolerance = 0.002;  ///< rad, end of step 2 (the poster's centre abeam)
  double feature_tolerance = 2e-4;  ///< rad (RMS of e), end of step 4
  double v_max = 0.3;            ///< m/s
  double w_max = 0.6;            ///< rad/s
};
std::string validate(const SphericalParams& p);

/// One cycle of a §3.6.4 law: the robot command from the current points (modified frame)
/// and the desired features. Bounded by v_max / w_max.
Command robotCommand(SphericalLaw law, const std::vector<Vec3>& points, const Eigen::VectorXd& s_star, double t_x,
                     double t_y, const SphericalParams& p);

/// §3.6.4.5, Fig. 3.28: 1 rotate to face the goal's x axis, 2 drive straight until the
/// poster's centre is abeam (φ_g = ±π/2, (3.47)–(3.49): the robot is on the axis), 3 rotate
/// to the goal's heading, 4 spherical IBVS along the axis. Steps 1 and 3 use the relative
/// heading (uθ_z, (3.44)–(3.46)) and the side of the axis; 2 and 4 the features only.
class SwitchingScheme {
 public:
  SwitchingScheme(const SphericalParams& p, double t_x, double t_y);
  void reset();
  /// back to step 1 (a lateral error step 4 cannot take out)
  void restart() { step_ = 1; }
  /// `points` in the current camera's modified frame, `s_star` their goal features,
  /// `heading` the robot's heading in the goal frame and `lateral` its y there (its sign
  /// and the lateral_tolerance test only). done: step 4 converged. Step 2 puts the camera
  /// on the axis: exact for a camera over the wheel axis' centre (t_x = t_y = 0, as in the
  /// simulator); otherwise the robot ends t_y ± t_x beside it (the sign of its side).
  Command compute(const std::vector<Vec3>& points, const Eigen::VectorXd& s_star, double heading, double lateral,
                  bool& done);
  int step() const { return step_; }

 private:
  SphericalParams p_;
  double t_x_, t_y_;
  int step_ = 1;
  double side_ = 1.0;  ///< +1: the robot is left of the goal's axis
};

}  // namespace vs_nav_control::spherical
