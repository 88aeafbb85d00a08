// Detection on synthetic warps of a rendered reference (known constrained homographies,
// noise, blur, 4x scale, viewpoints to 60 degrees, injected outliers) and on rendered views.
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "views.h"
#include "vs_nav_perception/detector.h"

using namespace vs_nav_perception;
using namespace vs_nav_perception::testing;

namespace {

const std::string kThesis = std::string(VS_NAV_SIM_WORLDS) + "/thesis_experiment.yaml";

struct Fixture {
  PosterScene scene{kThesis};
  cv::Mat reference;
  Quad region;
  Plane plane_ref;  // the poster's plane in the reference camera frame
  Fixture() {
    // the goal: 1.45 m in front of the poster, facing it
    reference = scene.render(5.0, 0.0, 0.0);
    scene.corners(5.0, 0.0, 0.0, region);
    plane_ref = transformPlane(scene.planeInMap(), scene.cameraPose(5.0, 0.0, 0.0).inverse());
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

}  // namespace

TEST(Detector, ReferenceRegionIsThePoster) {
  auto& f = fixture();
  ASSERT_EQ(f.region.size(), 4u);
  EXPECT_TRUE(isConvexQuad(f.region));
  EXPECT_GT(quadArea(f.region), 150.0 * 150.0);
  EXPECT_NEAR(f.plane_ref.d, 1.44, 1e-6);
  EXPECT_NEAR(f.plane_ref.n.z(), 1.0, 1e-9);
}

TEST(Detector, SyntheticConstrainedViewsToSubpixelCorners) {
  auto& f = fixture();
  LandmarkDetector det(f.reference, f.region, DetectorParams{});
  EXPECT_GT(det.referenceKeypoints(), 200);
  const Intrinsics& K = f.scene.K();
  const double d = f.plane_ref.d;
  struct Case {
    const char* what;
    double yaw, tx, tz, blur, noise;
  };
  std::vector<Case> cases = {{"identity", 0, 0, 0, 0, 0},
                             {"closer, noise", 0, 0, 0.5, 0, 3},
                             {"2x smaller, blur", 0, 0, -d, 1.2, 2},
                             {"4x smaller", 0, 0, -3 * d, 0, 2}};
  for (double deg : {20.0, 40.0, 60.0}) {
    // the same distance, the viewpoint turned about the poster's centre
    const double a = deg * M_PI / 180;
    cases.push_back({"viewpoint", -a, d * std::sin(a), d * (1 - std::cos(a)), 0.8, 2});
  }
  for (const auto& c : cases) {
    const Mat3 G = constrainedG(K, c.yaw, c.tx, c.tz, f.plane_ref);
    const cv::Mat view = warpView(f.reference, G, c.blur, c.noise, 7);
    const Detection r = det.detect(view, K);
    ASSERT_TRUE(r.found) << c.what << " " << c.yaw << ": " << r.reason;
    const double e = cornerError(r.G, G, f.region);
    std::printf("%-18s yaw %5.1f deg: %4d matches, %4d inliers, corner error %.3f px, %.0f ms\n", c.what,
                c.yaw * 180 / M_PI, r.matches, r.inliers, e, r.ms_total);
    EXPECT_LT(e, 1.0) << c.what << " yaw " << c.yaw;
  }
}

TEST(Detector, InjectedOutlierMatches) {
  auto& f = fixture();
  LandmarkDetector det(f.reference, f.region, DetectorParams{});
  const Intrinsics& K = f.scene.K();
  const Mat3 G = constrainedG(K, -0.5, 1.44 * std::sin(0.5), 1.44 * (1 - std::cos(0.5)), f.plane_ref);
  const cv::Mat view = toGray(warpView(f.reference, G, 0.8, 2, 3));
  std::vector<Vec2> a, b;
  det.match(view, a, b);
  const std::size_t good = a.size();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0, 639), V(0, 479);
  for (double extra : {1.0, 2.0, 4.0}) {  // 50, 67, 80 % outliers added to the real matches
    std::vector<Vec2> aa = a, bb = b;
    while (aa.size() < good * (1 + extra)) {
      aa.emplace_back(U(rng), V(rng));
      bb.emplace_back(U(rng), V(rng));
    }
    const Detection r = det.fromMatches(aa, bb, K, 640, 480);
    ASSERT_TRUE(r.found) << extra << ": " << r.reason;
    std::printf("%zu real matches + %.0f %% random: %d inliers, corner error %.3f px\n", good, 100 * extra / (1 + extra),
                r.inliers, cornerError(r.G, G, f.region));
    EXPECT_LT(cornerError(r.G, G, f.region), 1.0) << extra;
  }
}

TEST(Detector, RenderedViewsFromTheRoom) {
  auto& f = fixture();
  LandmarkDetector det(f.reference, f.region, DetectorParams{});
  const Intrinsics& K = f.scene.K();
  // robot poses 2.5-4.5 m from the poster, looking roughly at it
  const double poses[][3] = {{2.0, 0.0, 0.0}, {3.0, 0.6, -0.15}, {3.5, -0.8, 0.2}, {4.0, 0.3, 0.1}};
  for (const auto& p : poses) {
    Quad truth;
    ASSERT_TRUE(f.scene.corners(p[0], p[1], p[2], truth));
    const cv::Mat view = f.scene.render(p[0], p[1], p[2]);
    const Detection r = det.detect(view, K);
    ASSERT_TRUE(r.found) << p[0] << "," << p[1] << ": " << r.reason;
    double e = 0;
    for (int k = 0; k < 4; ++k) e += (r.corners[k] - truth[k]).norm() / 4;
    EXPECT_LT(e, 1.5) << p[0] << "," << p[1];
  }
}

TEST(Detector, RefusesWhatIsNotThere) {
  auto& f = fixture();
  LandmarkDetector det(f.reference, f.region, DetectorParams{});
  // a view of the room without the poster
  const Detection r = det.detect(f.scene.render(1.0, 0.0, M_PI), f.scene.K());
  EXPECT_FALSE(r.found);
  EXPECT_FALSE(r.reason.empty());
  Intrinsics zero;
  const Detection z = det.detect(f.reference, zero);
  EXPECT_FALSE(z.found);
  EXPECT_NE(z.reason.find("all zero"), std::string::npos) << z.reason;
}

TEST(Detector, BadReferences) {
  auto& f = fixture();
  EXPECT_THROW(LandmarkDetector(cv::Mat(), {}, DetectorParams{}), std::invalid_argument);
  // a blank reference has no features
  try {
    LandmarkDetector d(cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)), {}, DetectorParams{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SIFT features"), std::string::npos) << e.what();
  }
  // a region outside the image
  Quad out = {Vec2(-50, 0), Vec2(100, 0), Vec2(100, 100), Vec2(-50, 100)};
  EXPECT_THROW(LandmarkDetector(f.reference, out, DetectorParams{}), std::invalid_argument);
  DetectorParams bad;
  bad.ratio = 2;
  EXPECT_THROW(LandmarkDetector(f.reference, f.region, bad), std::invalid_argument);
}

TEST(Detector, OtherFeaturesFindThePosterToo) {
  // the selectable features (features.h), each with its own matching (L2 or Hamming): the
  // poster found, a 1.5x smaller view turned by 20 deg, corners within 1.5 px
  auto& f = fixture();
  const Intrinsics& K = f.scene.K();
  const double d = f.plane_ref.d, a = 20 * M_PI / 180;
  const Mat3 G = constrainedG(K, -a, 1.5 * d * std::sin(a), d - 1.5 * d * std::cos(a), f.plane_ref);
  const cv::Mat view = warpView(f.reference, G, 0.8, 2, 7);
  for (const char* name : {"orb", "akaze", "brisk"}) {
    DetectorParams p;
    p.feature = name;
    LandmarkDetector det(f.reference, f.region, p);
    const Detection r = det.detect(view, K);
    ASSERT_TRUE(r.found) << name << ": " << r.reason;
    EXPECT_LT(cornerError(r.G, G, f.region), 1.5) << name;
  }
  DetectorParams bad;
  bad.feature = "harris";
  EXPECT_NE(validate(bad).find("feature must be one of"), std::string::npos) << validate(bad);
  EXPECT_THROW(LandmarkDetector(f.reference, f.region, bad), std::invalid_argument);
}
