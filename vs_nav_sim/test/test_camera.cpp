// Rendering agrees with K and the camera pose; posters are neither rotated, mirrored nor
// lost in the wall behind them. Headless (EGL + llvmpipe).
#include <filesystem>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vs_nav_sim/camera.h"
#include "vs_nav_sim/geometry.h"
#include "vs_nav_sim/renderer.h"

using namespace vs_nav_sim;
namespace fs = std::filesystem;

namespace {

const std::string kWorlds = std::string(VS_NAV_SIM_DIR) + "/worlds";

/// A 4-quadrant texture: top-left red, top-right green, bottom-left blue, bottom-right yellow.
std::string quadrantTexture() {
  const auto path = (fs::temp_directory_path() / "vs_nav_quadrants.png").string();
  cv::Mat t(240, 180, CV_8UC3);
  t(cv::Rect(0, 0, 90, 120)).setTo(cv::Scalar(0, 0, 255));
  t(cv::Rect(90, 0, 90, 120)).setTo(cv::Scalar(0, 255, 0));
  t(cv::Rect(0, 120, 90, 120)).setTo(cv::Scalar(255, 0, 0));
  t(cv::Rect(90, 120, 90, 120)).setTo(cv::Scalar(0, 255, 255));
  cv::imwrite(path, t);
  return path;
}

enum class Hue { Red, Green, Blue, Yellow, Other };
Hue hue(const cv::Vec3b& bgr) {
  const int b = bgr[0], g = bgr[1], r = bgr[2];
  if (r > 150 && g < 80 && b < 80) return Hue::Red;
  if (g > 150 && r < 80 && b < 80) return Hue::Green;
  if (b > 150 && r < 80 && g < 80) return Hue::Blue;
  if (r > 150 && g > 150 && b < 80) return Hue::Yellow;
  return Hue::Other;
}

PinholeIntrinsics defaultK() { return simulatedCamera(); }

}  // namespace

TEST(Render, SmokePlaneAtKnownDistance) {
  // A flat wall 3 m ahead, 2 m wide, 0.4..1.6 m high, seen from 0.9 m: its image is the
  // rectangle K says, in the wall's colour, on the background.
  const World w = parseWorld(R"(
name: plane
robot: {start: [0, 0, 0]}
background: [0.0, 0.0, 1.0]
floor: {color: [0.0, 1.0, 0.0]}
obstacles: [{type: box, center: [3.05, 0.0], size: [0.1, 2.0, 1.6], color: [1.0, 0.0, 0.0]}]
)", "plane.yaml", kWorlds);
  const SceneGeometry g = buildGeometry(w);
  SceneRenderer r(g);
  const PinholeIntrinsics K = defaultK();
  const cv::Mat im = r.render(K, opticalInWorld({0, 0, 0}, Mount{0, 0, 0.9, 0}));
  ASSERT_EQ(im.cols, 640);
  ASSERT_EQ(im.rows, 480);
  ASSERT_EQ(im.type(), CV_8UC3);
  const double u0 = K.cx - K.fx * 1.0 / 3.0, u1 = K.cx + K.fx * 1.0 / 3.0;
  const double v0 = K.cy - K.fy * (1.6 - 0.9) / 3.0;  // top edge; the bottom is the floor line
  int left = -1, right = -1, top = -1;
  const int row = 240, col = 320;
  for (int u = 0; u < im.cols; ++u)
    if (hue(im.at<cv::Vec3b>(row, u)) == Hue::Red) {
      if (left < 0) left = u;
      right = u;
    }
  for (int v = 0; v < im.rows; ++v)
    if (hue(im.at<cv::Vec3b>(v, col)) == Hue::Red) {
      top = v;
      break;
    }
  EXPECT_NEAR(left, u0, 1.0);
  EXPECT_NEAR(right, u1, 1.0);
  EXPECT_NEAR(top, v0, 1.0);
  EXPECT_EQ(hue(im.at<cv::Vec3b>(5, 5)), Hue::Blue);      // background above
  EXPECT_EQ(hue(im.at<cv::Vec3b>(475, 5)), Hue::Green);   // floor below
}

TEST(Render, PrincipalPointConventionToATenthOfAPixel) {
  // Sweep the camera by tenths of a pixel across a vertical and a horizontal edge. With
  // pixel centres at integers (ROS/OpenCV), the first covered pixel is ceil(edge): the
  // mean of ceil(e) - e over uniform sub-pixel phases is 0.5. Any other value is an
  // offset between the renderer and K.
  const World w = parseWorld(R"(
name: edge
robot: {start: [0, 0, 0]}
background: [0.0, 0.0, 1.0]
floor: {color: [0.0, 0.0, 1.0]}
obstacles: [{type: box, center: [4.05, -1.0], size: [0.1, 2.0, 1.5], color: [1.0, 0.0, 0.0]}]
)", "edge.yaml", kWorlds);
  const SceneGeometry g = buildGeometry(w);
  SceneRenderer r(g);
  PinholeIntrinsics K = defaultK();
  K.cx = 310.25;  // off-centre on purpose
  K.cy = 251.75;
  const int n = 20;
  double du = 0, dv = 0;
  for (int k = 0; k < n; ++k) {
    const double phase = (k + 0.5) / n;  // sub-pixel shift of the edge
    // vertical edge: the box's left side at y = 0 (it spans y in [-2, 0])
    const double y_cam = -(phase) * 4.0 / K.fx;
    const Mount m{0, 0, 1.0, 0};
    const cv::Mat im = r.render(K, opticalInWorld({0, y_cam, 0}, m));
    const auto e = project(K, opticalInWorld({0, y_cam, 0}, m), Eigen::Vector3d(4.0, 0.0, 1.0));
    ASSERT_TRUE(e);
    int first = -1;
    for (int u = 0; u < im.cols && first < 0; ++u)
      if (hue(im.at<cv::Vec3b>(static_cast<int>(K.cy) + 40, u)) == Hue::Red) first = u;
    du += first - e->x();
    // horizontal edge: the box's top at z = 1.5, moving the camera height
    const Mount mz{0, 0, 1.0 + phase * 4.0 / K.fy, 0};
    const cv::Mat imz = r.render(K, opticalInWorld({0, 0, 0}, mz));
    const auto ez = project(K, opticalInWorld({0, 0, 0}, mz), Eigen::Vector3d(4.0, -1.0, 1.5));
    ASSERT_TRUE(ez);
    int top = -1;
    for (int v = 0; v < imz.rows && top < 0; ++v)
      if (hue(imz.at<cv::Vec3b>(v, static_cast<int>(ez->x()) + 60)) == Hue::Red) top = v;
    dv += top - ez->y();
  }
  EXPECT_NEAR(du / n, 0.5, 0.1) << "horizontal offset of the renderer vs K: " << du / n - 0.5 << " px";
  EXPECT_NEAR(dv / n, 0.5, 0.1) << "vertical offset of the renderer vs K: " << dv / n - 0.5 << " px";
}

TEST(Render, BoxSilhouetteWithinOnePixelFromRandomPoses) {
  const World w = parseWorld(R"(
name: box
robot: {start: [0, 0, 0]}
background: [0.0, 0.0, 1.0]
floor: {color: [0.0, 0.0, 1.0]}
obstacles: [{type: box, center: [0.0, 0.0], size: [0.6, 0.4, 0.8], yaw_deg: 25, color: [1.0, 0.0, 0.0]}]
)", "box.yaml", kWorlds);
  const SceneGeometry g = buildGeometry(w);
  SceneRenderer r(g);
  const PinholeIntrinsics K = defaultK();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> D(1.5, 5.0), A(-M_PI, M_PI), Y(-0.25, 0.25);
  std::vector<Eigen::Vector3d> corners;
  const Eigen::Rotation2Dd R(25 * M_PI / 180);
  for (double z : {0.0, 0.8})
    for (double sx : {-0.3, 0.3})
      for (double sy : {-0.2, 0.2}) {
        const Eigen::Vector2d p = R * Eigen::Vector2d(sx, sy);
        corners.emplace_back(p.x(), p.y(), z);
      }
  for (int k = 0; k < 8; ++k) {
    const double d = D(rng), a = A(rng);
    const Pose2D robot{d * std::cos(a), d * std::sin(a), wrapAngle(a + M_PI + Y(rng))};
    const auto T = opticalInWorld(robot, Mount{0, 0, 0.9, 0});
    const cv::Mat im = r.render(K, T);
    std::vector<cv::Point2f> proj;
    for (const auto& c : corners) {
      const auto p = project(K, T, c);
      ASSERT_TRUE(p);
      proj.emplace_back(float(p->x()), float(p->y()));
    }
    std::vector<cv::Point2f> hull;
    cv::convexHull(proj, hull);
    int checked = 0;
    for (int v = 0; v < im.rows; v += 2)
      for (int u = 0; u < im.cols; u += 2) {
        const double s = cv::pointPolygonTest(hull, cv::Point2f(float(u), float(v)), true);
        if (std::abs(s) < 1.0) continue;  // within 1 px of the predicted outline
        const bool red = hue(im.at<cv::Vec3b>(v, u)) == Hue::Red;
        ASSERT_EQ(red, s > 0) << "pose " << k << " pixel (" << u << "," << v << ") distance " << s;
        ++checked;
      }
    EXPECT_GT(checked, 1000);
  }
}

TEST(Render, PosterTopLeftAppearsTopLeftOnWallsOfBothOrientations) {
  const std::string tex = quadrantTexture();
  const World w = parseWorld(R"(
name: posters
robot: {start: [0, 0, 0]}
walls:
  - {from: [4.0, -3.0], to: [4.0, 3.0], color: [0.5, 0.5, 0.5]}
  - {from: [-3.0, 4.0], to: [3.0, 4.0], color: [0.5, 0.5, 0.5]}
posters:
  - {image: )" + tex + R"(, center: [3.94, 0.0, 0.9], yaw_deg: 180, width: 0.9, height: 1.2}
  - {image: )" + tex + R"(, center: [0.0, 3.94, 0.9], yaw_deg: -90, width: 0.9, height: 1.2}
)", "posters.yaml", kWorlds);
  const SceneGeometry g = buildGeometry(w);
  SceneRenderer r(g);
  const PinholeIntrinsics K = defaultK();
  for (double yaw : {0.0, M_PI / 2}) {
    SCOPED_TRACE("camera yaw " + std::to_string(yaw));
    const cv::Mat im = r.render(K, opticalInWorld({0, 0, yaw}, Mount{0, 0, 0.9, 0}));
    // quadrant centres: +-0.225 m sideways, +-0.3 m up/down, at 3.94 m
    const double du = K.fx * 0.225 / 3.94, dv = K.fy * 0.3 / 3.94;
    auto at = [&](double su, double sv) {
      return hue(im.at<cv::Vec3b>(int(std::lround(K.cy + sv * dv)), int(std::lround(K.cx + su * du))));
    };
    EXPECT_EQ(at(-1, -1), Hue::Red);
    EXPECT_EQ(at(+1, -1), Hue::Green);
    EXPECT_EQ(at(-1, +1), Hue::Blue);
    EXPECT_EQ(at(+1, +1), Hue::Yellow);
  }
}

TEST(Render, PosterOneCentimetreOffTheWallIsVisibleFromHalfAMetreToSixMetres) {
  const std::string tex = quadrantTexture();
  const World w = parseWorld(R"(
name: far
robot: {start: [0, 0, 0]}
walls: [{from: [6.5, -3.0], to: [6.5, 3.0], color: [0.5, 0.5, 0.5]}]
posters: [{image: )" + tex + R"(, center: [6.44, 0.0, 0.9], yaw_deg: 180, width: 0.558, height: 0.735}]
)", "far.yaml", kWorlds);
  const SceneGeometry g = buildGeometry(w);
  SceneRenderer r(g);
  const PinholeIntrinsics K = defaultK();
  for (double dist : {0.6, 1.5, 3.0, 4.5, 6.0}) {
    const Pose2D robot{6.44 - dist, 0.0, 0.0};
    const cv::Mat im = r.render(K, opticalInWorld(robot, Mount{0, 0, 0.9, 0}));
    const double hw = std::min(K.fx * 0.279 / dist, 300.0), hh = std::min(K.fy * 0.3675 / dist, 220.0);
    int total = 0, poster = 0;
    for (int v = int(K.cy - hh) + 2; v <= int(K.cy + hh) - 2; ++v)
      for (int u = int(K.cx - hw) + 2; u <= int(K.cx + hw) - 2; ++u) {
        if (std::abs(u - K.cx) < 2 || std::abs(v - K.cy) < 2) continue;  // quadrant borders
        ++total;
        poster += hue(im.at<cv::Vec3b>(v, u)) != Hue::Other;
      }
    ASSERT_GT(total, 100);
    EXPECT_GT(double(poster) / total, 0.99) << "at " << dist << " m only " << poster << "/" << total;
  }
}

TEST(Render, SameViewSameImage) {
  const World w = loadWorld(kWorlds + "/thesis_experiment.yaml");
  const SceneGeometry g = buildGeometry(w);
  SceneRenderer r(g);
  const auto T = opticalInWorld({0.3, 0.1, 0.05}, Mount{});
  const cv::Mat a = r.render(simulatedCamera(), T);
  r.render(simulatedCamera(), opticalInWorld({1, 1, 1}, Mount{}));
  const cv::Mat b = r.render(simulatedCamera(), T);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  // the poster is in view from the start and textured
  cv::Scalar mean, sd;
  cv::meanStdDev(a, mean, sd);
  EXPECT_GT(sd[0], 10.0);
}

TEST(Camera, ProjectionAndValidation) {
  PinholeIntrinsics K = simulatedCamera();
  const auto T = opticalInWorld({0, 0, 0}, Mount{0, 0, 1.0, 0});
  const auto p = project(K, T, {2.0, 0.0, 1.0});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), K.cx, 1e-12);
  EXPECT_NEAR(p->y(), K.cy, 1e-12);
  const auto left = project(K, T, {2.0, 0.5, 1.5});  // left and up -> smaller u and v
  EXPECT_LT(left->x(), K.cx);
  EXPECT_LT(left->y(), K.cy);
  EXPECT_FALSE(project(K, T, {-1.0, 0.0, 1.0}));
  EXPECT_TRUE(validate(K).empty());
  K.fx = 0;
  EXPECT_NE(validate(K).find("focal"), std::string::npos);
}
