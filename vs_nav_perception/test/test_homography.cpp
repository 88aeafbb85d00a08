#include <random>

#include <gtest/gtest.h>

#include "vs_nav_perception/estimation.h"
#include "vs_nav_perception/homography.h"

using namespace vs_nav_perception;

namespace {

Intrinsics camera() { return Intrinsics::centred(554, 640, 480); }

/// A camera moving in the horizontal plane (yaw about the optical y axis, translation in
/// x-z) in front of a vertical plane: the situation of (1.38)-(1.39).
struct Scenario {
  Mat3 H;  ///< normalized, ref -> cur
  Plane plane;
  Pose3 T_cur_ref;
};

Scenario randomScenario(std::mt19937& rng) {
  std::uniform_real_distribution<double> A(-0.6, 0.6), D(1.0, 5.0), Y(-0.4, 0.4), T(-0.8, 0.8);
  Scenario s;
  const double a = A(rng);
  s.plane.n = Vec3(std::sin(a), 0, std::cos(a));
  s.plane.d = D(rng);
  Pose3 T_ref_cur = Pose3::Identity();
  T_ref_cur.linear() = Eigen::AngleAxisd(Y(rng), Vec3::UnitY()).toRotationMatrix();
  T_ref_cur.translation() = Vec3(T(rng), 0, T(rng));
  s.T_cur_ref = T_ref_cur.inverse();
  s.H = planarHomography(s.T_cur_ref, s.plane);
  return s;
}

/// Points on the plane seen in the reference camera (normalized) and their images.
void planePoints(const Scenario& s, int n, std::mt19937& rng, std::vector<Vec2>& x1, std::vector<Vec2>& x2) {
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  x1.clear();
  x2.clear();
  while (static_cast<int>(x1.size()) < n) {
    const Vec2 a(U(rng), U(rng) * 0.75);
    const Vec3 b = s.H * Vec3(a.x(), a.y(), 1);
    if (b.z() <= 0.1) continue;
    x1.push_back(a);
    x2.emplace_back(b.x() / b.z(), b.y() / b.z());
  }
}

double relDiff(Mat3 a, Mat3 b) {
  a /= a.norm();
  b /= b.norm();
  if ((a - b).norm() > (a + b).norm()) b = -b;
  return (a - b).norm();
}

}  // namespace

TEST(ConstrainedHomography, TheModelHasTheStructureOf140) {
  std::mt19937 rng(1);
  for (int k = 0; k < 20; ++k) {
    const Mat3 H = randomScenario(rng).H;
    EXPECT_NEAR(H(0, 1), 0, 1e-12);
    EXPECT_NEAR(H(1, 0), 0, 1e-12);
    EXPECT_NEAR(H(1, 2), 0, 1e-12);
    EXPECT_NEAR(H(2, 1), 0, 1e-12);
    EXPECT_NEAR(H(1, 1), 1, 1e-12);
  }
}

TEST(ConstrainedHomography, TwoMatchesGiveTheExactHomography) {
  std::mt19937 rng(2);
  for (int k = 0; k < 100; ++k) {
    const Scenario s = randomScenario(rng);
    std::vector<Vec2> x1, x2;
    planePoints(s, 2, rng, x1, x2);
    Mat3 H;
    ASSERT_TRUE(constrainedHomography(x1, x2, H));
    EXPECT_LT(relDiff(H, s.H), 1e-9) << k;
    planePoints(s, 50, rng, x1, x2);  // and the least-squares solution on many
    ASSERT_TRUE(constrainedHomography(x1, x2, H));
    EXPECT_LT(relDiff(H, s.H), 1e-9);
  }
}

TEST(ConstrainedHomography, DegenerateInputIsRefused) {
  Mat3 H;
  EXPECT_FALSE(constrainedHomography({Vec2(0.1, 0.1)}, {Vec2(0.1, 0.1)}, H));
  EXPECT_FALSE(constrainedHomography({Vec2(0.1, 0.1), Vec2(0.1, 0.1)}, {Vec2(0.2, 0.1), Vec2(0.2, 0.1)}, H));
}

TEST(GeneralHomography, FourMatchesGiveTheExactHomography) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-0.3, 0.3);
  for (int k = 0; k < 50; ++k) {
    Mat3 Ht;
    Ht << 1 + U(rng), U(rng), 100 * U(rng), U(rng), 1 + U(rng), 100 * U(rng), 1e-3 * U(rng), 1e-3 * U(rng), 1;
    std::vector<Vec2> a, b;
    for (const auto& p : {Vec2(10, 20), Vec2(600, 40), Vec2(580, 450), Vec2(30, 400), Vec2(300, 200)}) {
      a.push_back(p);
      b.push_back(transfer(Ht, p));
    }
    Mat3 H;
    ASSERT_TRUE(generalHomography(a, b, H));
    EXPECT_LT(relDiff(H, Ht), 1e-9);
  }
}

namespace {

struct MatchSet {
  std::vector<Vec2> m1, m2;
  Mat3 G_true;
};

MatchSet matches(std::mt19937& rng, const Intrinsics& K, int n, double outlier_ratio, double noise_px) {
  MatchSet ms;
  const Scenario s = randomScenario(rng);
  ms.G_true = K.K() * s.H * K.Kinv();
  std::normal_distribution<double> N(0, noise_px);
  std::uniform_real_distribution<double> Ux(0, K.width - 1), Uy(0, K.height - 1), U01(0, 1);
  while (static_cast<int>(ms.m1.size()) < n) {
    const Vec2 a(Ux(rng), Uy(rng));
    if (U01(rng) < outlier_ratio) {
      ms.m1.push_back(a);
      ms.m2.emplace_back(Ux(rng), Uy(rng));
      continue;
    }
    double w;
    const Vec2 b = transfer(ms.G_true, a, &w);
    if (w <= 0) continue;
    ms.m1.push_back(a);
    ms.m2.push_back(b + Vec2(N(rng), N(rng)));
  }
  return ms;
}

double err(const Mat3& G, const Mat3& Gt, const Intrinsics& K) {
  double e = 0;
  for (const auto& c : {Vec2(100, 100), Vec2(540, 100), Vec2(540, 380), Vec2(100, 380)})
    e = std::max(e, (transfer(G, c) - transfer(Gt, c)).norm());
  return e;
}

}  // namespace

TEST(Ransac, TwoPointIsNotWorseThanFourPointAtEqualBudgets) {
  const Intrinsics K = camera();
  for (double outliers : {0.5, 0.7, 0.8}) {
    int ok2 = 0, ok4 = 0, hyp2 = 0, hyp4 = 0;
    const int trials = 60;
    for (int t = 0; t < trials; ++t) {
      std::mt19937 rng(100 + t);
      const MatchSet ms = matches(rng, K, 200, outliers, 0.7);
      RansacParams p;
      p.max_iterations = 300;  // the same budget for both
      p.seed = t + 1;
      p.method = HomographyMethod::kTwoPoint;
      const auto r2 = estimateHomography(ms.m1, ms.m2, K, p);
      p.method = HomographyMethod::kFourPointLoop;
      const auto r4 = estimateHomography(ms.m1, ms.m2, K, p);
      ok2 += r2.found && err(r2.G, ms.G_true, K) < 2.0;
      ok4 += r4.found && err(r4.G, ms.G_true, K) < 2.0;
      hyp2 += r2.first_success + 1;
      hyp4 += r4.first_success + 1;
    }
    std::printf("outliers %.0f %%: 2-point %d/%d found (first success after %.1f hypotheses on average), "
                "4-point %d/%d (%.1f)\n",
                100 * outliers, ok2, trials, double(hyp2) / trials, ok4, trials, double(hyp4) / trials);
    EXPECT_GE(ok2, ok4) << outliers;
    EXPECT_GE(ok2, trials * 95 / 100) << outliers;
  }
}

TEST(Ransac, InliersGiveSubpixelCornersAndTheIterationCountAdapts) {
  const Intrinsics K = camera();
  std::mt19937 rng(7);
  const MatchSet ms = matches(rng, K, 300, 0.0, 0.5);
  RansacParams p;
  const auto r = estimateHomography(ms.m1, ms.m2, K, p);
  ASSERT_TRUE(r.found);
  EXPECT_LT(err(r.G, ms.G_true, K), 0.5);
  EXPECT_LT(r.hypotheses, 20);  // w ~ 1: (1.37) stops almost at once
  EXPECT_GT(r.inliers, 280);
  // the constrained structure survives in H_N
  EXPECT_NEAR(r.H_N(0, 1), 0, 1e-9);
  EXPECT_NEAR(r.H_N(1, 2), 0, 1e-9);
  p.method = HomographyMethod::kFourPoint;  // OpenCV's findHomography
  const auto r4 = estimateHomography(ms.m1, ms.m2, K, p);
  ASSERT_TRUE(r4.found);
  EXPECT_LT(err(r4.G, ms.G_true, K), 1.0);
}

TEST(Ransac, MethodNames) {
  bool ok;
  EXPECT_EQ(parseMethod("2pt", &ok), HomographyMethod::kTwoPoint);
  EXPECT_TRUE(ok);
  EXPECT_EQ(parseMethod("4pt", &ok), HomographyMethod::kFourPoint);
  parseMethod("5pt", &ok);
  EXPECT_FALSE(ok);
}

TEST(Ransac, BunchedMatchesEndWithoutAModel) {
  // every image point matched to reference points within 3 px of each other (SIFT's ratio
  // test lets many image keypoints match one reference keypoint): no minimal sample exists;
  // the estimate must end, not found (it once drew samples for ever, the detector's thread
  // spinning at 100 % with the poster in plain view)
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0, 600), jitter(-1.5, 1.5);
  std::vector<Vec2> ref, cur;
  for (int i = 0; i < 30; ++i) {
    ref.emplace_back(300 + jitter(rng), 200 + jitter(rng));
    cur.emplace_back(u(rng), u(rng) * 0.8);
  }
  for (auto method : {HomographyMethod::kTwoPoint, HomographyMethod::kFourPointLoop}) {
    RansacParams p;
    p.method = method;
    const HomographyResult r = estimateHomography(ref, cur, camera(), p);
    EXPECT_FALSE(r.found);
    EXPECT_LE(r.hypotheses, p.max_iterations);
  }
  // two distinct reference points among the bunch: a 2-point sample exists and is found
  ref[7] = Vec2(100, 100);
  RansacParams p;
  const HomographyResult r = estimateHomography(ref, cur, camera(), p);
  EXPECT_GE(r.hypotheses, 1);
}

TEST(Quads, FlatCornerListsAndTheLargestOfThem) {
  EXPECT_TRUE(quadOf({}).empty());
  EXPECT_TRUE(quadOf({1, 2, 3, 4, 5, 6}).empty());  // not four corners
  const Quad q = quadOf({10, 10, 50, 10, 50, 40, 10, 40});
  ASSERT_EQ(q.size(), 4u);
  EXPECT_EQ(q[2], Vec2(50, 40));
  // two posters in the rendered view: the larger is the region, whichever comes first
  const std::vector<double> two{0, 0, 10, 0, 10, 10, 0, 10, 100, 100, 300, 100, 300, 250, 100, 250};
  const Quad big = largestQuad(two);
  ASSERT_EQ(big.size(), 4u);
  EXPECT_EQ(big[0], Vec2(100, 100));
  EXPECT_NEAR(quadArea(big), 200.0 * 150.0, 1e-9);
  EXPECT_TRUE(largestQuad({1, 2, 3}).empty());
}
