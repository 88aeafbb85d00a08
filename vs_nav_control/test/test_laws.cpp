// Each law against hand-computed values, signs included.
#include <gtest/gtest.h>

#include <visp3/visual_features/vpFeaturePoint.h>

#include "vs_nav_control/avoidance.h"
#include "vs_nav_control/harness.h"
#include "vs_nav_control/positioning.h"
#include "vs_nav_control/robot_model.h"
#include "vs_nav_control/safety.h"
#include "vs_nav_control/visual_servo.h"

using namespace vs_nav_control;
using vs_nav_obstacles::BSpline;
using vs_nav_obstacles::Points;

namespace {

BSpline straight(const Vec2& a, const Vec2& b) { return BSpline::interpolate(Points{a, b}); }

BSpline circle(double r, int n = 48) {
  Points p;
  for (int i = 0; i <= n; ++i) {
    const double a = -M_PI / 2 - M_PI * 0.9 + 1.8 * M_PI * i / n;  // counter-clockwise, open at the top
    p.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return BSpline::interpolate(p);
}

/// The four corners of the default poster seen from `robot`, and the desired ones from the goal.
struct PosterView {
  harness::Poster poster;
  CameraMount mount{0.0, 0.0, 0.9};
  Pose2D goal{5.0, 0.0, 0.0};
  std::vector<Vec2> project(const Pose2D& r, std::vector<double>* Z = nullptr) const {
    std::vector<Vec2> x;
    for (const auto& c : poster.corners()) {
      Vec2 q;
      double z;
      projectPoint(r, mount, c, q, &z);
      x.push_back(q);
      if (Z) Z->push_back(z);
    }
    return x;
  }
  VisualState state(const Pose2D& r) const {
    harness::Harness h({}, poster, goal, mount, 0.25, harness::HarnessParams{});
    const auto t = h.observe(r, 0.0, true);
    VisualState s;
    s.x = t.corners;
    s.H_N = t.H_N;
    s.plane = t.plane;
    s.Z = depthsOnPlane(s.x, *t.plane);
    return s;
  }
  DesiredFeatures desired() const {
    DesiredFeatures d;
    d.x = project(goal, &d.Z);
    return d;
  }
};

}  // namespace

// ---- models ----------------------------------------------------------------------------

TEST(RobotModel, InteractionMatrixIsVispsFeaturePoint) {
  for (double x : {-0.4, 0.0, 0.3})
    for (double y : {-0.2, 0.1})
      for (double Z : {0.7, 2.5}) {
        vpFeaturePoint p;
        p.buildFrom(x, y, Z);
        const vpMatrix L = p.interaction();
        const auto M = pointInteraction(x, y, Z);
        for (int i = 0; i < 2; ++i)
          for (int j = 0; j < 6; ++j) EXPECT_NEAR(M(i, j), L[i][j], 1e-12) << i << "," << j;
      }
}

TEST(RobotModel, JacobianMatchesFiniteDifferencesOfProjection) {
  // (3.1)-(3.2): the image motion L J [v w]ᵀ of a world point equals its projection's
  // numerical derivative, for a camera mounted ahead and to the left of the wheel axis
  const CameraMount m{0.12, 0.05, 0.9};
  const Pose2D r{1.0, -0.5, 0.3};
  const Vec3 P(4.0, 0.4, 1.3);
  const double v = 0.3, w = -0.4, dt = 1e-6;
  Vec2 x0, x1;
  double Z;
  ASSERT_TRUE(projectPoint(r, m, P, x0, &Z));
  ASSERT_TRUE(projectPoint(vs_nav_obstacles::unicycleStep(r, v, w, dt), m, P, x1));
  const Eigen::Vector2d predicted = pointInteraction(x0.x(), x0.y(), Z) * robotJacobian(m) * Eigen::Vector2d(v, w);
  EXPECT_NEAR(predicted.x(), (x1.x() - x0.x()) / dt, 1e-5);
  EXPECT_NEAR(predicted.y(), (x1.y() - x0.y()) / dt, 1e-5);
  // the columns by hand: v moves the camera along z; w turns it by -w about its y axis
  const auto J = robotJacobian(m);
  EXPECT_DOUBLE_EQ(J(2, 0), 1.0);
  EXPECT_DOUBLE_EQ(J(0, 1), -0.12);
  EXPECT_DOUBLE_EQ(J(2, 1), -0.05);
  EXPECT_DOUBLE_EQ(J(4, 1), -1.0);
}

// ---- path following and avoidance (2.10)-(2.19) ----------------------------------------

TEST(PathFollowing, Equation211ByHand) {
  // w = -v (k δ + α + 2 k sin α - χ cos α) = -0.2 (0.2 + 0.2 + 4 sin 0.2 - 0.5 cos 0.2)
  EXPECT_NEAR(pathFollowingOmega(0.2, 0.1, 0.2, 0.5, 2.0), -0.1409288, 1e-6);
  // on the path, aligned: the curvature alone, turning left on a left-turning path
  EXPECT_NEAR(pathFollowingOmega(0.2, 0.0, 0.0, 0.5, 2.0), 0.1, 1e-12);
  // left of the path: turn right (towards it)
  EXPECT_LT(pathFollowingOmega(0.2, 0.3, 0.0, 0.0, 1.0), 0.0);
  EXPECT_GT(pathFollowingOmega(0.2, -0.3, 0.0, 0.0, 1.0), 0.0);
}

TEST(Envelope, ErrorsBesideAStraightBoundary) {
  const BSpline wall = straight({-5, 0}, {5, 0});  // travel +x along increasing t
  const double d0 = 0.5;
  // left of the boundary, going +x: the obstacle is on the right, clockwise
  auto e = envelopeErrors(wall, Pose2D{0, 0.7, 0}, +1, d0);
  EXPECT_NEAR(e.delta_obs, 0.7, 1e-9);
  EXPECT_NEAR(e.delta, 0.2, 1e-9);  // (2.10a): 0.2 m outside ξ0
  EXPECT_NEAR(e.alpha, 0.0, 1e-9);
  EXPECT_NEAR(e.chi, 0.0, 1e-9);
  EXPECT_TRUE(e.clockwise);
  EXPECT_LT(pathFollowingOmega(0.2, e.delta, e.alpha, e.chi, 2.0), 0.0);  // closes in, turning right
  // the other side of the boundary, going -x: the obstacle is again on the right
  e = envelopeErrors(wall, Pose2D{0, -0.7, M_PI}, -1, d0);
  EXPECT_NEAR(e.delta_obs, 0.7, 1e-9);
  EXPECT_NEAR(e.alpha, 0.0, 1e-9);
  EXPECT_TRUE(e.clockwise);
  // too close, obstacle on the left (counter-clockwise): δ = -0.3 - (-0.5) = +0.2, turn right, away
  e = envelopeErrors(wall, Pose2D{0, -0.3, 0}, +1, d0);
  EXPECT_NEAR(e.delta_obs, -0.3, 1e-9);
  EXPECT_NEAR(e.delta, 0.2, 1e-9);
  EXPECT_FALSE(e.clockwise);
  EXPECT_LT(pathFollowingOmega(0.2, e.delta, e.alpha, e.chi, 2.0), 0.0);
  // heading 0.3 rad to the left of the travel direction
  e = envelopeErrors(wall, Pose2D{0, 0.7, 0.3}, +1, d0);
  EXPECT_NEAR(e.alpha, 0.3, 1e-9);
}

TEST(Envelope, CurvatureOfTheOffsetCurve) {
  // (2.10c) round a circle of radius 1: ξ0 outside has radius 1.5, inside 0.5
  const BSpline c = circle(1.0);
  auto e = envelopeErrors(c, Pose2D{0, -1.5, 0}, +1, 0.5);  // outside, counter-clockwise
  EXPECT_NEAR(e.chi_obs, 1.0, 0.02);
  EXPECT_NEAR(e.delta_obs, -0.5, 1e-3);
  EXPECT_FALSE(e.clockwise);
  EXPECT_NEAR(e.chi, 1.0 / 1.5, 0.02);
  // the path-following law keeps the robot on ξ0: w = v χ when δ = α = 0
  EXPECT_NEAR(pathFollowingOmega(0.2, e.delta, e.alpha, e.chi, 2.0), 0.2 / 1.5, 0.01);
  // going round it clockwise from outside (travel against t)
  e = envelopeErrors(c, Pose2D{0, -1.5, M_PI}, -1, 0.5);
  EXPECT_NEAR(e.chi_obs, -1.0, 0.02);
  EXPECT_TRUE(e.clockwise);
  EXPECT_NEAR(e.chi, -1.0 / 1.5, 0.02);
  EXPECT_LT(pathFollowingOmega(0.2, e.delta, e.alpha, e.chi, 2.0), 0.0);  // turning right round it
  // inside the circle (the concave side, which a convex chain only shows through noise):
  // the curvature is passed on, not amplified towards 1 / (r - d0)
  e = envelopeErrors(c, Pose2D{0, -0.5, 0}, +1, 0.5);
  EXPECT_NEAR(e.delta_obs, 0.5, 1e-3);
  EXPECT_NEAR(e.chi, 1.0, 0.02);
  // a sharp bend seen from outside: ξ0's curvature tends to 1 / d0, never more
  e.chi_obs = 0;
  const BSpline corner = BSpline::interpolate(Points{{-2, 0}, {-0.05, 0}, {0, 0.05}, {0, 2}});
  e = envelopeErrors(corner, Pose2D{0.35, -0.35, M_PI / 4}, +1, 0.5);
  EXPECT_LE(std::abs(e.chi), 2.0 + 1e-9);
  EXPECT_GT(std::abs(e.chi), 1.0);
}

TEST(Envelope, TravelDirectionFollowsTheHeading) {
  const BSpline wall = straight({-5, 0}, {5, 0});
  EXPECT_EQ(travelDirection(wall, Pose2D{0, 1, 0.2}), 1);
  EXPECT_EQ(travelDirection(wall, Pose2D{0, 1, M_PI - 0.2}), -1);
}

TEST(PotentialField, Equations217To219ByHand) {
  AvoidanceParams p;
  p.k1 = 0.02;
  p.k2 = 1.0;
  p.d_plus = 0.8;
  // (2.17): 0.02 / 0.16 (1/0.4 - 1/0.8) - (0.4 - 0.8) = 0.15625 + 0.4
  EXPECT_NEAR(repulsiveForce(0.4, p), 0.55625, 1e-9);
  EXPECT_NEAR(repulsiveForce(0.8, p), 0.0, 1e-12);
  EXPECT_EQ(repulsiveForce(1.0, p), 0.0);
  // (2.18): on ξ0 and aligned the force points along the motion; closer than d0 it turns
  // away from the obstacle (left when it is on the right, clockwise)
  EXPECT_NEAR(forceDirection(0.0, 0.5, 0.5, true), 0.0, 1e-12);
  EXPECT_NEAR(forceDirection(0.0, 0.25, 0.5, true), M_PI / 4, 1e-12);
  EXPECT_NEAR(forceDirection(0.0, 0.25, 0.5, false), -M_PI / 4, 1e-12);
  // (2.19)
  p.method = AvoidanceMethod::kPotentialField;
  p.kv = 0.5;
  p.kw = 1.0;
  p.Dx = 0.5;
  p.d0 = 0.5;
  EnvelopeErrors e;
  e.delta_obs = 0.25;
  e.alpha = 0.0;
  e.clockwise = true;
  const Command c = avoidanceCommand(e, p);
  const double F = repulsiveForce(0.25, p);
  EXPECT_NEAR(c.v, std::min(p.v, 0.5 * F * std::cos(M_PI / 4)), 1e-9);
  EXPECT_NEAR(c.w, std::min(p.w_max, 2.0 * F * std::sin(M_PI / 4)), 1e-9);
  EXPECT_GT(c.w, 0.0);
}

TEST(Blending, DirectAndSmoothSwitching) {
  AvoidanceParams p;  // d0 0.5, d_plus 1.0, d_e 0.3, v 0.2, w_max 1.0
  p.switching = Switching::kDirect;  // (2.13), switching at d0 + v / w_max = 0.7
  EXPECT_EQ(blendingWeight(0.75, false, p), 0.0);
  EXPECT_EQ(blendingWeight(0.6, false, p), 1.0);
  EXPECT_EQ(blendingWeight(0.4, false, p), 1.0);
  EXPECT_EQ(blendingWeight(0.4, true, p), 0.0);
  p.d_switch = 0.5;  // the thesis's literal (2.13)
  EXPECT_EQ(blendingWeight(0.6, false, p), 0.0);
  EXPECT_EQ(blendingWeight(0.45, false, p), 1.0);
  p.switching = Switching::kSmooth;  // (2.14)
  EXPECT_EQ(blendingWeight(1.1, false, p), 0.0);
  EXPECT_NEAR(blendingWeight(0.65, false, p), 0.35 / 0.5, 1e-12);
  EXPECT_NEAR(blendingWeight(0.65, true, p), 0.35 / 0.7, 1e-12);
  EXPECT_NEAR(blendingWeight(0.4, true, p), 0.6 / 0.7, 1e-12);
  EXPECT_EQ(blendingWeight(0.25, true, p), 1.0);
  EXPECT_EQ(blendingWeight(0.4, false, p), 1.0);
  // (2.12)
  const Command b = blend(Command{0.3, 0.2}, Command{0.1, -0.4}, 0.25);
  EXPECT_NEAR(b.v, 0.25, 1e-12);
  EXPECT_NEAR(b.w, 0.05, 1e-12);
}

TEST(Escape, Equation215) {
  // counter-clockwise (obstacle on the left): escape when the goal turns right of the avoidance
  EXPECT_TRUE(escapeCondition(0.1, 0.3, false));
  EXPECT_FALSE(escapeCondition(0.3, 0.1, false));
  // clockwise (obstacle on the right): escape when the goal turns left of it
  EXPECT_TRUE(escapeCondition(0.3, 0.1, true));
  EXPECT_FALSE(escapeCondition(0.1, 0.3, true));
}

TEST(VirtualLine, Section3553) {
  // the line from (0, 0) heading 0; robot 0.5 m to its left, heading 0.2:
  // w = -0.2 (1 × 0.5 + 0.2 + 2 sin 0.2)
  EXPECT_NEAR(virtualLineOmega(Pose2D{0, 0, 0}, Pose2D{1, 0.5, 0.2}, 0.2, 1.0), -0.2194678, 1e-6);
  // the same geometry rotated by 90°
  EXPECT_NEAR(virtualLineOmega(Pose2D{0, 0, M_PI / 2}, Pose2D{-0.5, 1, M_PI / 2 + 0.2}, 0.2, 1.0), -0.2194678, 1e-6);
  EXPECT_TRUE(virtualEscape(0.3, 0.2));
  EXPECT_FALSE(virtualEscape(0.1, 0.2));
  EXPECT_FALSE(virtualEscape(-0.3, 0.2));
  EXPECT_TRUE(virtualEscape(-0.3, -0.2));
}

// ---- safety ----------------------------------------------------------------------------

TEST(Safety, LimitsAndNonFiniteCommands) {
  SafetyParams p;  // v 0.4, w 1.0, acc 0.8 / 2.0
  Command c = limitCommand(Command{1.0, -3.0}, Command{0.4, -1.0}, 0.1, p);
  EXPECT_DOUBLE_EQ(c.v, 0.4);
  EXPECT_DOUBLE_EQ(c.w, -1.0);
  c = limitCommand(Command{0.4, 0.0}, Command{0.0, 0.0}, 0.1, p);
  EXPECT_NEAR(c.v, 0.08, 1e-12);  // acceleration limit
  c = limitCommand(Command{std::nan(""), 0.5}, Command{0.3, 0.5}, 0.1, p);
  EXPECT_NEAR(c.v, 0.22, 1e-12);  // NaN: braking, not a jump
  EXPECT_NEAR(c.w, 0.3, 1e-12);
  c = limitCommand(Command{INFINITY, 0.0}, Command{NAN, NAN}, NAN, p);
  EXPECT_TRUE(c.finite());
}

TEST(Safety, EmergencyStopInTheDirectionOfMotion) {
  SafetyParams p;  // radius 0.25 + 0.05, 0.4 s ahead
  const std::vector<Vec2> ahead{{0.38, 0.0}}, behind{{-0.38, 0.0}}, inside{{0.2, 0.0}};
  EXPECT_TRUE(emergencyStop(ahead, Command{0.3, 0.0}, p));
  EXPECT_FALSE(emergencyStop(behind, Command{0.3, 0.0}, p));
  EXPECT_TRUE(emergencyStop(behind, Command{-0.3, 0.0}, p));
  EXPECT_FALSE(emergencyStop(ahead, Command{0.0, 0.8}, p));   // turning in place moves nothing
  EXPECT_FALSE(emergencyStop(inside, Command{0.0, 0.8}, p));
  EXPECT_TRUE(emergencyStop(inside, Command{0.1, 0.0}, p));   // inside and moving towards it
  EXPECT_FALSE(emergencyStop(inside, Command{-0.1, 0.0}, p)); // backing away is allowed
  EXPECT_FALSE(emergencyStop({{0.6, 0.0}}, Command{0.3, 0.0}, p));
}

// ---- goal-driven laws (3.12)-(3.26) ------------------------------------------------------

TEST(VisualServo, Equation312ByHand) {
  // w = -L_w⁺ (λ e + L_v v), L_w a column: e = (0.1, 0), L_v = (0.5, 0), L_w = (-1, 0)
  Eigen::VectorXd e(2), Lv(2), Lw(2);
  e << 0.1, 0;
  Lv << 0.5, 0;
  Lw << -1, 0;
  EXPECT_NEAR(GoalDrivenController::omegaFor(e, Lv, Lw, 0.2, 0.6), 0.16, 1e-12);
}

TEST(VisualServo, EveryLawTurnsTowardsThePosterAndStopsAtTheGoal) {
  const PosterView pv;
  const auto desired = pv.desired();
  for (auto law : {GoalLaw::kIJP, GoalLaw::kIJPU, GoalLaw::kIJC, GoalLaw::kIJCU, GoalLaw::kPBVS, GoalLaw::kHVS}) {
    ServoParams sp;
    sp.law = law;
    GoalDrivenController g(desired, pv.mount, sp);
    SCOPED_TRACE(toString(law));
    // at the goal: nothing to do
    const Command at = g.compute(pv.state(pv.goal));
    EXPECT_NEAR(at.v, 0.0, 1e-6);
    EXPECT_NEAR(at.w, 0.0, 1e-6);
    // turned right of the goal heading: the poster appears on the left, turn left
    EXPECT_GT(g.compute(pv.state(Pose2D{5.0, 0.0, -0.1})).w, 0.02);
    EXPECT_LT(g.compute(pv.state(Pose2D{5.0, 0.0, 0.1})).w, -0.02);
    // 1.5 m behind the goal: forward; 0.4 m past it: backward
    EXPECT_GT(g.compute(pv.state(Pose2D{3.5, 0.0, 0.0})).v, 0.05);
    EXPECT_LT(g.compute(pv.state(Pose2D{5.4, 0.0, 0.0})).v, -0.02);
    // to the right of the axis, facing along it: the poster is on the left; the image laws
    // turn towards it
    if (law != GoalLaw::kPBVS && law != GoalLaw::kHVS) {
      EXPECT_GT(g.compute(pv.state(Pose2D{3.5, -0.4, 0.0})).w, 0.0);
    }
  }
}

TEST(VisualServo, ProfiledAndConstantLinearVelocity) {
  const PosterView pv;
  ServoParams sp;
  sp.profiled = false;
  GoalDrivenController constant(pv.desired(), pv.mount, sp);
  EXPECT_NEAR(constant.compute(pv.state(Pose2D{4.9, 0.0, 0.0})).v, sp.v_max, 1e-12);
  sp.profiled = true;
  GoalDrivenController profiled(pv.desired(), pv.mount, sp);
  const auto s = pv.state(Pose2D{4.9, 0.0, 0.0});
  EXPECT_NEAR(profiled.compute(s).v, sp.v_max * std::tanh(profiled.error(s) / sp.e_ref), 1e-12);
  EXPECT_LT(profiled.compute(s).v, 0.5 * sp.v_max);
}

TEST(VisualServo, HomographyMotionAndGoalPose) {
  const PosterView pv;
  for (const Pose2D& r : {Pose2D{3.0, 0.4, 0.1}, Pose2D{4.2, -0.3, -0.2}, Pose2D{5.3, 0.1, 0.05}}) {
    const auto s = pv.state(r);
    const auto m = motionFromHomography(s.H_N, s.plane);
    ASSERT_TRUE(m);
    // the rotation between the goal camera and this one is the heading difference about the camera's y axis
    EXPECT_NEAR(std::atan2(m->R(0, 2), m->R(0, 0)), r.theta - pv.goal.theta, 1e-6);
    // the homography up to scale and sign, as a tracker gives it
    for (double scale : {1.0, 2.5, -0.7}) {
      const auto q = poseFromHomography(scale * s.H_N, *s.plane, pv.mount);
      ASSERT_TRUE(q);
      EXPECT_NEAR(q->x, r.x - pv.goal.x, 1e-6);
      EXPECT_NEAR(q->y, r.y - pv.goal.y, 1e-6);
      EXPECT_NEAR(q->theta, r.theta - pv.goal.theta, 1e-6);
    }
  }
}

TEST(VisualServo, DepthsOnAPlane) {
  const Plane p{Vec3(0, 0, 1), 2.0};
  const auto Z = depthsOnPlane({{0.1, 0.2}, {-0.3, 0.0}}, p);
  EXPECT_DOUBLE_EQ(Z[0], 2.0);
  EXPECT_DOUBLE_EQ(Z[1], 2.0);
  const Plane tilted{Vec3(std::sin(0.3), 0, std::cos(0.3)), 2.0};
  EXPECT_NEAR(depthsOnPlane({{0.5, 0.0}}, tilted)[0], 2.0 / (0.5 * std::sin(0.3) + std::cos(0.3)), 1e-12);
}

TEST(Validation, BadParametersAreNamed) {
  ServoParams s;
  s.lambda = -1;
  EXPECT_NE(validate(s).find("lambda"), std::string::npos);
  AvoidanceParams a;
  a.d_plus = 0.3;
  EXPECT_NE(validate(a).find("d_plus"), std::string::npos);
  PositioningParams p;
  p.max_heading = 2.0;
  EXPECT_NE(validate(p).find("max_heading"), std::string::npos);
  SafetyParams sf;
  sf.acc_v = 0;
  EXPECT_NE(validate(sf).find("acc_v"), std::string::npos);
  EXPECT_THROW(PositioningController(PositioningScheme::kAxis, p), std::invalid_argument);
  bool ok = true;
  parseGoalLaw("IBVS", &ok);
  EXPECT_FALSE(ok);
  EXPECT_EQ(parseGoalLaw("IJCU", &ok), GoalLaw::kIJCU);
  EXPECT_TRUE(ok);
  parsePositioning("polar", &ok);
  EXPECT_FALSE(ok);
}

TEST(RobotModel, TheCameraMountingComesFromItsPoseAndOnlyAForwardLevelOneIsTaken) {
  // the optical frame as the simulator's tf gives it (base_link -> camera_link -> camera_optical)
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  std::string why;
  const auto m = cameraMountFromPose(R, Eigen::Vector3d(0.15, -0.02, 0.55), 0.035, &why);
  ASSERT_TRUE(m) << why;
  EXPECT_DOUBLE_EQ(m->t_x, 0.15);
  EXPECT_DOUBLE_EQ(m->t_y, -0.02);
  EXPECT_DOUBLE_EQ(m->height, 0.55);
  // a pose that agrees: cameraPose with that mounting gives the same rotation
  EXPECT_LT((cameraPose(Pose2D{}, *m).linear() - R).norm(), 1e-12);
  // within the tolerance: a degree of pitch
  const Eigen::Matrix3d pitch1 = Eigen::AngleAxisd(1.0 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix() * R;
  EXPECT_TRUE(cameraMountFromPose(pitch1, Eigen::Vector3d(0, 0, 0.9), 0.035, &why));
  // refused with the angle: pitched 10 deg down, looking sideways, the body frame given for
  // the optical one (z up), a camera upside down
  const std::vector<Eigen::Matrix3d> bad{
      Eigen::AngleAxisd(10.0 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix() * R,
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R, Eigen::Matrix3d::Identity(),
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix() * R};
  for (const auto& B : bad) {
    why.clear();
    EXPECT_FALSE(cameraMountFromPose(B, Eigen::Vector3d(0, 0, 0.9), 0.035, &why));
    EXPECT_NE(why.find("deg off"), std::string::npos) << why;
  }
  Eigen::Matrix3d nan = R;
  nan(0, 0) = std::nan("");
  EXPECT_FALSE(cameraMountFromPose(nan, Eigen::Vector3d(0, 0, 0.9), 0.035, &why));
}
