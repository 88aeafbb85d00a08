// The visual state predicted during a loss (§3.5.5.2): for a known motion of the robot, the
// corners, their depths, the plane and the homography (3.31) are what the camera sees from
// where the robot got to.
#include <gtest/gtest.h>

#include <cmath>

#include "vs_nav_control/harness.h"
#include "vs_nav_control/visual_prediction.h"
#include "vs_nav_obstacles/pose2d.h"

using namespace vs_nav_control;

namespace {

const CameraMount kMount{0.12, -0.05, 0.9};  // off the wheel axis: the base-to-camera motion matters

struct View {
  std::vector<Vec2> x;
  std::vector<double> Z;
  Plane plane;  ///< the poster's, in this camera frame
};

View look(const Pose2D& robot, const harness::Poster& poster) {
  View v;
  const Eigen::Isometry3d T_cam_world = cameraPose(robot, kMount).inverse();
  std::vector<Vec3> P;
  for (const auto& c : poster.corners()) {
    Vec2 q;
    double z = 0;
    EXPECT_TRUE(projectPoint(robot, kMount, c, q, &z));
    v.x.push_back(q);
    v.Z.push_back(z);
    P.push_back(T_cam_world * c);
  }
  v.plane.n = (P[1] - P[0]).cross(P[3] - P[0]).normalized();
  v.plane.d = v.plane.n.dot(P[0]);
  if (v.plane.d < 0) v.plane.n = -v.plane.n, v.plane.d = -v.plane.d;
  return v;
}

Vec2 map(const Mat3& H, const Vec2& x) {
  const Vec3 h = H * Vec3(x.x(), x.y(), 1.0);
  return Vec2(h.x() / h.z(), h.y() / h.z());
}

}  // namespace

TEST(VisualPrediction, AKnownMotionMovesTheFeaturesAsTheCameraSeesThem) {
  const harness::Poster poster;
  const VisualPrediction vp(kMount, 1.5);
  const Pose2D a{2.0, 0.6, -0.1};
  const View seen = look(a, poster);
  // forward, to the right and turning left: the poster moves in the image, and grows
  for (const Pose2D& b : {Pose2D{2.8, 0.1, 0.25}, Pose2D{3.5, -0.4, 0.3}, Pose2D{2.0, 0.6, 0.2}}) {
    const View truth = look(b, poster);
    const VisualState s = vp.predict(seen.x, Mat3::Identity(), seen.plane, vs_nav_obstacles::between(a, b));
    ASSERT_EQ(s.x.size(), 4u);
    ASSERT_EQ(s.Z.size(), 4u);
    ASSERT_TRUE(s.plane.has_value());
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(s.x[i].x(), truth.x[i].x(), 1e-9) << "corner " << i;
      EXPECT_NEAR(s.x[i].y(), truth.x[i].y(), 1e-9) << "corner " << i;
      EXPECT_NEAR(s.Z[i], truth.Z[i], 1e-9) << "corner " << i;
      // (3.31): the recovered homography takes the image then (here the reference) to now
      const Vec2 h = map(s.H_N, seen.x[i]);
      EXPECT_NEAR(h.x(), truth.x[i].x(), 1e-9);
      EXPECT_NEAR(h.y(), truth.x[i].y(), 1e-9);
    }
    EXPECT_NEAR((s.plane->n - truth.plane.n).norm(), 0.0, 1e-9);
    EXPECT_NEAR(s.plane->d, truth.plane.d, 1e-9);
  }
}

TEST(VisualPrediction, TheHomographyFromAReferenceIsCarriedOn) {
  // H_N maps the reference's image to the one seen then: the prediction maps it to now
  const harness::Poster poster;
  const VisualPrediction vp(kMount, 1.5);
  const Pose2D ref{4.2, 0.0, 0.0}, a{2.5, 0.8, -0.3}, b{3.0, 0.2, 0.1};
  const View r = look(ref, poster), seen = look(a, poster), truth = look(b, poster);
  const Pose2D ra = vs_nav_obstacles::between(ref, a);
  const VisualState then = vp.predict(r.x, Mat3::Identity(), r.plane, ra);
  const VisualState s = vp.predict(seen.x, then.H_N, seen.plane, vs_nav_obstacles::between(a, b));
  for (int i = 0; i < 4; ++i) {
    const Vec2 h = map(s.H_N, r.x[i]);
    EXPECT_NEAR(h.x(), truth.x[i].x(), 1e-9);
    EXPECT_NEAR(h.y(), truth.x[i].y(), 1e-9);
  }
}

TEST(VisualPrediction, WithoutAPlaneTheUniformDepth) {
  // facing the poster 2 m away: every corner at z_bar = 2, so the prediction is exact too,
  // and says nothing of depths or plane
  const harness::Poster poster;  // at x = 6.44, facing -x
  const VisualPrediction vp(kMount, 2.0);
  const Pose2D a{6.44 - 2.0 - kMount.t_x, -kMount.t_y, 0.0}, b{4.9, 0.3, 0.2};
  const View seen = look(a, poster), truth = look(b, poster);
  for (double z : seen.Z) ASSERT_NEAR(z, 2.0, 1e-12);
  const VisualState s = vp.predict(seen.x, Mat3::Identity(), std::nullopt, vs_nav_obstacles::between(a, b));
  ASSERT_EQ(s.x.size(), 4u);
  EXPECT_TRUE(s.Z.empty());
  EXPECT_FALSE(s.plane.has_value());
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(s.x[i].x(), truth.x[i].x(), 1e-9);
    EXPECT_NEAR(s.x[i].y(), truth.x[i].y(), 1e-9);
  }
  // a wrong z_bar: the turn alone is still right, the translation is not
  const VisualPrediction wrong(kMount, 4.0);
  const VisualState w = wrong.predict(seen.x, Mat3::Identity(), std::nullopt, vs_nav_obstacles::between(a, b));
  EXPECT_GT((w.x[0] - truth.x[0]).norm(), 1e-3);
}

TEST(VisualPrediction, NoMotionGivesWhatWasSeenAndBehindTheCameraNothing) {
  const harness::Poster poster;
  const VisualPrediction vp(kMount, 1.5);
  const Pose2D a{2.0, 0.6, -0.1};
  const View seen = look(a, poster);
  Mat3 H = Mat3::Identity();
  H(0, 2) = 0.1;
  const VisualState same = vp.predict(seen.x, H, seen.plane, Pose2D{});
  ASSERT_EQ(same.x.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(same.x[i], seen.x[i]);
    EXPECT_NEAR(same.Z[i], seen.Z[i], 1e-9);
  }
  EXPECT_EQ(same.H_N, H);
  // turned half round: the poster is behind the camera, there are no features
  EXPECT_TRUE(vp.predict(seen.x, H, seen.plane, Pose2D{0.0, 0.0, M_PI}).x.empty());
  // driven past it
  EXPECT_TRUE(vp.predict(seen.x, H, seen.plane, vs_nav_obstacles::between(a, Pose2D{7.0, 0.0, 0.0})).x.empty());
}
