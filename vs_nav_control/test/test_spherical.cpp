// Spherical IBVS (§3.6, Appendix C): the interaction matrix against the projection's
// numerical derivative, the Appendix C camera simulations, the modified frame against the
// conventional one, the mobile-robot laws, the switching scheme, and a virtual target
// behind the image plane.
#include <gtest/gtest.h>

#include <random>

#include "vs_nav_control/spherical.h"
#include "vs_nav_obstacles/collision.h"

using namespace vs_nav_control;
using namespace vs_nav_control::spherical;

namespace {

Eigen::Vector2d thetaPhi(const Vec3& P) {
  const Angles a = anglesOf(projectPoint(P));
  return {a.theta, a.phi};
}

/// The point seen from a camera that moved with twist (v, ω) during dt: Ṗ = −v − ω × P.
Vec3 moved(const Vec3& P, const Vec6& twist, double dt) {
  const Vec3 v = twist.head<3>(), w = twist.tail<3>();
  // exact for a constant twist over a short dt: rotate by −ω dt, translate by −v dt
  const double a = w.norm() * dt;  // signed with dt
  const Mat3 R = w.norm() > 0 ? Eigen::AngleAxisd(-a, w.normalized()).toRotationMatrix() : Mat3::Identity();
  return R * (P - v * dt);
}

struct CameraRun {
  std::vector<Eigen::VectorXd> errors;
  std::vector<Vec6> twists;  ///< in the optical frame
  double final_error = 0.0;
  Eigen::Vector3d final_position;
};

/// Appendix C: four points at (±1, 0, ±1) in the world, the desired camera at (0, 2.5, 0)
/// with rpy (π/2, 0, π) (optical axis along −y, looking at them), 6-DOF IBVS on (θ, φ).
CameraRun simulateCamera(const Vec3& start, const Mat3& R_start, SphereFrame frame,
                         const std::vector<Vec3>& world_points, double lambda = 0.5, double dt = 0.02,
                         int steps = 1000) {
  const auto sim = spherical::simulateCamera(world_points, start, R_start, Vec3(0, 2.5, 0), rxyz(M_PI / 2, 0, M_PI),
                                             frame, lambda, dt, steps);
  CameraRun run;
  run.errors = sim.errors;
  run.twists = sim.twists;
  run.final_error = sim.errors.back().norm();
  run.final_position = sim.positions.back();
  return run;
}

const std::vector<Vec3> kSymmetric = {Vec3(-1, 0, -1), Vec3(-1, 0, 1), Vec3(1, 0, 1), Vec3(1, 0, -1)};

/// Σ over the run of |Δ twist| (the velocity's total variation) and the peak |twist|.
std::pair<double, double> smoothness(const CameraRun& r) {
  double tv = 0, peak = 0;
  for (std::size_t k = 0; k < r.twists.size(); ++k) {
    peak = std::max(peak, r.twists[k].norm());
    if (k) tv += (r.twists[k] - r.twists[k - 1]).norm();
  }
  return {tv, peak};
}

}  // namespace

TEST(Spherical, ProjectionsAgree) {
  // (3.34) of the perspective point = (3.32) of the 3-D point in front of the camera
  const Vec3 P(0.4, -0.3, 2.0);
  const Vec3 a = projectPoint(P), b = projectNormalized(P.x() / P.z(), P.y() / P.z());
  EXPECT_LT((a - b).norm(), 1e-15);
  // a point behind the camera has no perspective image but a spherical one: θ > π/2
  const Angles back = anglesOf(projectPoint(Vec3(0.4, -0.3, -2.0)));
  EXPECT_GT(back.theta, M_PI / 2);
  EXPECT_NEAR(back.phi, std::atan2(-0.3, 0.4), 1e-15);
  EXPECT_FALSE(projectPoint(Vec3::Zero()).allFinite());
}

TEST(Spherical, InteractionMatrixMatchesTheNumericalDerivative) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3, 3);
  int n = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec3 P(u(rng), u(rng), u(rng));  // anywhere around the camera, behind included
    if (std::hypot(P.x(), P.y()) < 0.2) continue;
    const Angles a = anglesOf(projectPoint(P));
    const Mat26 L = interaction(a.theta, a.phi, P.norm());
    for (int j = 0; j < 6; ++j) {
      Vec6 t = Vec6::Zero();
      t(j) = 1.0;
      const double h = 1e-6;
      const Eigen::Vector2d d = (thetaPhi(moved(P, t, h)) - thetaPhi(moved(P, t, -h))) / (2 * h);
      Eigen::Vector2d dd = d;
      dd(1) = wrapAngle(d(1) * 2 * h) / (2 * h);
      EXPECT_NEAR(dd(0), L(0, j), 1e-6) << "P " << P.transpose() << " column " << j;
      EXPECT_NEAR(dd(1), L(1, j), 1e-6) << "P " << P.transpose() << " column " << j;
    }
    ++n;
  }
  EXPECT_GT(n, 150);
}

TEST(Spherical, PlanarReductionAndRobotJacobian) {
  // (3.37) = columns v_x, v_y, ω_z of (3.35); (3.35)·(3.38) = the features' rate under the
  // robot's own motion (unicycle with the camera at (t_x, t_y)), numerically
  const Vec3 P(2.0, 0.7, 0.3);  // modified frame: ahead, left, above
  const Angles a = anglesOf(P);
  const Mat26 L = interaction(a.theta, a.phi, P.norm());
  const Mat23 Lp = planarInteraction(a.theta, a.phi, P.norm());
  EXPECT_EQ(Lp.col(0), L.col(0));
  EXPECT_EQ(Lp.col(1), L.col(1));
  EXPECT_EQ(Lp.col(2), L.col(5));
  const double t_x = 0.2, t_y = -0.05;
  const std::vector<Vec3> goal = {P};
  for (const Eigen::Vector2d& vw : {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1), Eigen::Vector2d(0.3, -0.7)}) {
    const double h = 1e-6;
    auto s_at = [&](double dt) {
      const Pose2D q = vs_nav_obstacles::unicycleStep(Pose2D{}, vw(0), vw(1), dt);
      return features(pointsFromRobotPose(goal, q, t_x, t_y));
    };
    // the robot's points at the origin pose equal P seen from the camera at (t_x, t_y)
    const auto p0 = pointsFromRobotPose(goal, Pose2D{}, t_x, t_y)[0];
    EXPECT_LT((p0 - P).norm(), 1e-12);
    const Eigen::VectorXd d = (s_at(h) - s_at(-h)) / (2 * h);
    const Eigen::Vector2d model = L * robotJacobian(t_x, t_y) * vw;
    EXPECT_NEAR(d(0), model(0), 1e-6);
    EXPECT_NEAR(d(1), model(1), 1e-6);
  }
}

TEST(Spherical, AppendixCZTranslationAndRotationAreDecoupled) {
  // C.1: pure translation along the optical axis, from 8 m to 2.5 m
  {
    const auto r = simulateCamera(Vec3(0, 8, 0), rxyz(M_PI / 2, 0, M_PI), SphereFrame::kConventional, kSymmetric);
    EXPECT_LT(r.final_error, 1e-4 * r.errors.front().norm());
    EXPECT_LT((r.final_position - Vec3(0, 2.5, 0)).norm(), 1e-3);
    for (const auto& t : r.twists) {
      EXPECT_LT(std::abs(t(0)) + std::abs(t(1)), 1e-9 * (1 + std::abs(t(2))));
      EXPECT_LT(t.tail<3>().norm(), 1e-9);
    }
    // exponential, decoupled decrease: e(k+1) = (1 - λ dt) e(k) for every component
    for (std::size_t k = 1; k < 50; ++k)
      for (Eigen::Index i = 0; i < r.errors[k].size(); ++i)
        if (std::abs(r.errors[k - 1](i)) > 1e-6) {
          EXPECT_NEAR(r.errors[k](i) / r.errors[k - 1](i), 1 - 0.5 * 0.02, 2e-3);
        }
  }
  // C.2: a rotation of π about the optical axis: a pure rotation, no retreat along it (the
  // perspective IBVS retreats to infinity here)
  {
    const auto r = simulateCamera(Vec3(0, 2.5, 0), rxyz(M_PI / 2, 0, 0), SphereFrame::kConventional, kSymmetric);
    EXPECT_LT(r.final_error, 1e-3);
    double max_v = 0;
    for (const auto& t : r.twists) max_v = std::max(max_v, t.head<3>().norm());
    EXPECT_LT(max_v, 1e-9);
    EXPECT_LT((r.final_position - Vec3(0, 2.5, 0)).norm(), 1e-9);
  }
  // C.3: both at once
  {
    const auto r = simulateCamera(Vec3(0, 8, 0), rxyz(M_PI / 2, 0, 0), SphereFrame::kConventional, kSymmetric);
    EXPECT_LT(r.final_error, 1e-3);
    for (const auto& t : r.twists) {
      EXPECT_LT(std::abs(t(0)) + std::abs(t(1)) + std::abs(t(3)) + std::abs(t(4)), 1e-9);
    }
  }
}

TEST(Spherical, AppendixCXAxisCasesShowTheCoupling) {
  // C.4: a translation along x gives unwanted v_z and ω_y (conventional frame)
  const auto tr = simulateCamera(Vec3(2, 2.5, 0), rxyz(M_PI / 2, 0, M_PI), SphereFrame::kConventional, kSymmetric);
  double vz = 0, wy = 0, vx = 0;
  for (const auto& t : tr.twists) {
    vx = std::max(vx, std::abs(t(0)));
    vz = std::max(vz, std::abs(t(2)));
    wy = std::max(wy, std::abs(t(4)));
  }
  std::printf("C.4 x translation: max |v_x| %.3f, unwanted max |v_z| %.3f, |w_y| %.3f\n", vx, vz, wy);
  EXPECT_GT(vz, 0.02 * vx);
  EXPECT_GT(wy, 0.02 * vx);
  EXPECT_LT(tr.final_error, 1e-3);
  // C.5: a rotation of π/2 about x (the points at the edge of a hemisphere: no perspective
  // image at all) gives unwanted translations along y and z, and still converges
  const auto rot = simulateCamera(Vec3(0, 2.5, 0), rxyz(0, 0, M_PI), SphereFrame::kConventional, kSymmetric);
  double vy = 0, vz2 = 0;
  for (const auto& t : rot.twists) vy = std::max(vy, std::abs(t(1))), vz2 = std::max(vz2, std::abs(t(2)));
  std::printf("C.5 x rotation: unwanted max |v_y| %.3f, |v_z| %.3f, final error %.2e\n", vy, vz2, rot.final_error);
  EXPECT_GT(vy + vz2, 0.05);
  EXPECT_LT(rot.final_error, 1e-3);
}

TEST(Spherical, ModifiedFrameGivesSmootherVelocities) {
  // Fig. 3.19 vs 3.20: from (2, 2.5, 0), rpy (0, 0, π), the conventional frame shakes at the
  // start; the modified one (x optical, y left, z up) moves smoothly
  const Vec3 c(2, 2.5, 0);
  const Mat3 R = rxyz(0, 0, M_PI);
  const auto conv = simulateCamera(c, R, SphereFrame::kConventional, kSymmetric);
  const auto mod = simulateCamera(c, R, SphereFrame::kModified, kSymmetric);
  const auto [tv_c, peak_c] = smoothness(conv);
  const auto [tv_m, peak_m] = smoothness(mod);
  std::printf("velocity total variation: conventional %.3f, modified %.3f; peak |twist| %.3f vs %.3f\n", tv_c, tv_m,
              peak_c, peak_m);
  EXPECT_LT(mod.final_error, 1e-3);
  EXPECT_LT(tv_m, tv_c);
}

namespace {
struct RobotRun {
  Pose2D final;
  double e0 = 0, e_end = 0, e_min = 1e9;
  bool done = false;
  int behind_frames = 0;  ///< cycles with a point behind the image plane (x < 0, modified)
  int behind_servoed = 0; ///< ... in step 2, which servoes the features themselves
};

constexpr double kPoster = 1.44;  // m ahead of the goal (the thesis world)

RobotRun driveLaw(SphericalLaw law, Pose2D q, double dt = 0.05, double max_time = 120) {
  const SphericalParams p;
  const auto goal = symmetricVirtualPoints(kPoster, 0.279, 0.3675);
  const Eigen::VectorXd s_star = features(goal);
  RobotRun r;
  double last = 1e9;
  for (double t = 0; t < max_time; t += dt) {
    const auto pts = pointsFromRobotPose(goal, q, 0, 0);
    const double e = featureError(features(pts), s_star).norm();
    if (t == 0) r.e0 = e;
    r.e_min = std::min(r.e_min, e);
    // §3.6.4.2: with a constant speed the robot stops when the error begins to increase
    if (law == SphericalLaw::kConstantV && e > last) break;
    last = e;
    const Command c = robotCommand(law, pts, s_star, 0, 0, p);
    q = vs_nav_obstacles::unicycleStep(q, c.v, c.w, dt);
  }
  r.e_end = featureError(features(pointsFromRobotPose(goal, q, 0, 0)), s_star).norm();
  r.final = q;
  return r;
}

RobotRun driveSwitching(Pose2D q, double dt = 0.02, double max_time = 200) {
  const SphericalParams p;
  const auto goal = symmetricVirtualPoints(kPoster, 0.279, 0.3675);
  const Eigen::VectorXd s_star = features(goal);
  SwitchingScheme sw(p, 0, 0);
  RobotRun r;
  for (double t = 0; t < max_time; t += dt) {
    const auto pts = pointsFromRobotPose(goal, q, 0, 0);
    for (const auto& x : pts)
      if (x.x() <= 0) {
        ++r.behind_frames;
        if (sw.step() == 2) ++r.behind_servoed;
        break;
      }
    bool done = false;
    const Command c = sw.compute(pts, s_star, q.theta, q.y, done);
    if (done) {
      r.done = true;
      break;
    }
    q = vs_nav_obstacles::unicycleStep(q, c.v, c.w, dt);
  }
  r.final = q;
  return r;
}
}  // namespace

TEST(Spherical, MobileRobotLawsReduceTheError) {
  // §3.6.4.2-4: each law from several poses behind the goal. They bring the features
  // towards the goal's (the thesis: "the final configuration is always different with the
  // desired one because of the nonholonomic constraint")
  for (auto law : {SphericalLaw::kConstantV, SphericalLaw::kErrorScaling, SphericalLaw::kVelocityScaling})
    for (const Pose2D q0 : {Pose2D{-2.0, 0.3, 0.0}, Pose2D{-1.5, -0.4, 0.2}, Pose2D{-3.0, 0.2, -0.1}}) {
      SCOPED_TRACE(std::string(toString(law)) + " from " + std::to_string(q0.x) + ", " + std::to_string(q0.y));
      const auto r = driveLaw(law, q0);
      EXPECT_LT(r.e_min, 0.35 * r.e0);
      EXPECT_LT(std::hypot(r.final.x, r.final.y), std::hypot(q0.x, q0.y));
    }
}

TEST(Spherical, SwitchingSchemeEndsWithinTwoCentimetresAndOneDegree) {
  for (const Pose2D q0 : {Pose2D{-2.0, 0.6, 0.2}, Pose2D{-1.0, -0.8, -0.4}, Pose2D{-3.0, 1.2, 0.0},
                          Pose2D{-0.6, 0.3, 0.5}, Pose2D{-2.5, 0.0, 0.3}}) {
    SCOPED_TRACE(std::to_string(q0.x) + ", " + std::to_string(q0.y) + ", " + std::to_string(q0.theta));
    const auto r = driveSwitching(q0);
    ASSERT_TRUE(r.done);
    EXPECT_LT(std::hypot(r.final.x, r.final.y), 0.02);
    EXPECT_LT(std::abs(r.final.theta) * 180 / M_PI, 1.0);
  }
}

TEST(Spherical, ConvergesWhenTheVirtualTargetIsBehindTheImagePlane) {
  // beside the goal facing away from the poster (as after going round an obstacle): every
  // virtual corner is behind the image plane, where a perspective controller must refuse
  // (no image point exists); the spherical switching scheme still ends at the goal
  const Pose2D q0{-1.2, 0.9, 1.9};
  const auto start = pointsFromRobotPose(symmetricVirtualPoints(kPoster, 0.279, 0.3675), q0, 0, 0);
  for (const auto& p : start) EXPECT_LT(p.x(), 0.0);  // behind: x is the optical axis
  const auto r = driveSwitching(q0);
  EXPECT_GT(r.behind_frames, 0);
  // step 2 ends with the poster abeam: half the corners behind the image plane (a
  // perspective projection would put them at infinity on the way), servoed all the same
  EXPECT_GT(r.behind_servoed, 10);
  ASSERT_TRUE(r.done);
  EXPECT_LT(std::hypot(r.final.x, r.final.y), 0.02);
  EXPECT_LT(std::abs(r.final.theta) * 180 / M_PI, 1.0);
}

TEST(Spherical, BadInputGivesNoMotion) {
  const Eigen::VectorXd s_star = features(symmetricVirtualPoints(kPoster, 0.3, 0.3));
  const SphericalParams p;
  std::vector<Vec3> pts = symmetricVirtualPoints(kPoster, 0.3, 0.3);
  pts[1] = Vec3(0, 0, 0);  // at the centre
  Command c = robotCommand(SphericalLaw::kErrorScaling, pts, s_star, 0, 0, p);
  EXPECT_EQ(c.v, 0.0);
  EXPECT_EQ(c.w, 0.0);
  pts[1] = Vec3(std::nan(""), 0, 0);
  c = robotCommand(SphericalLaw::kVelocityScaling, pts, s_star, 0, 0, p);
  EXPECT_EQ(c.v, 0.0);
  EXPECT_TRUE(cameraVelocity(pts, s_star, 0.5).isZero());
  SphericalParams bad;
  bad.lambda_v = -1;
  EXPECT_FALSE(validate(bad).empty());
  EXPECT_THROW(SwitchingScheme(bad, 0, 0), std::invalid_argument);
}
