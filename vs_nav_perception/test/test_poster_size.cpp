// The poster's size from its tracked corners and the measured motion (poster_structure.h),
// and which size the estimation uses (poster_size.h): a given size kept when right, replaced
// by the measured scale when wrong, the measured size when none is given.
#include <random>

#include <gtest/gtest.h>

#include "vs_nav_perception/poster_size.h"

using namespace vs_nav_perception;

namespace {

/// The optical frame of a level camera 0.9 m above a robot at (x, y, yaw) (odom).
Pose3 cameraAt(double x, double y, double yaw) {
  Pose3 T = Pose3::Identity();
  T.linear().col(0) = Vec3(std::sin(yaw), -std::cos(yaw), 0);  // right
  T.linear().col(1) = Vec3(0, 0, -1);                          // down
  T.linear().col(2) = Vec3(std::cos(yaw), std::sin(yaw), 0);   // forward
  T.translation() = Vec3(x, y, 0.9);
  return T;
}

/// A vertical poster facing -x, its centre at c: TL TR BR BL seen from the start.
std::array<Vec3, 4> posterCorners(const Vec3& c, double w, double h) {
  return {c + Vec3(0, w / 2, h / 2), c + Vec3(0, -w / 2, h / 2), c + Vec3(0, -w / 2, -h / 2),
          c + Vec3(0, w / 2, -h / 2)};
}

std::vector<Vec2> project(const std::array<Vec3, 4>& P, const Pose3& T, double noise_px, std::mt19937& rng) {
  std::normal_distribution<double> N(0.0, noise_px / 554.0);
  std::vector<Vec2> x;
  for (const auto& p : P) {
    const Vec3 q = T.inverse() * p;
    x.emplace_back(q.x() / q.z() + N(rng), q.y() / q.z() + N(rng));
  }
  return x;
}

/// A drive towards the poster with a swerve (the first metres of a run, 5 cm steps).
std::vector<Pose3> approach(double length) {
  std::vector<Pose3> path;
  for (double s = 0; s <= length + 1e-9; s += 0.05) path.push_back(cameraAt(s, 0.25 * std::sin(s), 0.1 * std::cos(s)));
  return path;
}

const Vec3 kCentre(7.44, 0.3, 1.0);

}  // namespace

TEST(PosterStructure, ExactViewsGiveTheSize) {
  // a drive across the room (the poster seen from directions 25° apart): everything exact
  const auto P = posterCorners(kCentre, 0.9, 0.9);
  PosterStructureParams pp;
  pp.scale_sigma_floor = 0.0;  // the noise's sigma alone
  PosterStructure s(pp);
  std::mt19937 rng(1);
  for (double u = 0; u <= 2.0 + 1e-9; u += 0.05) s.addView(project(P, cameraAt(u, 1.5 - 1.5 * u, 0.1), 0.0, rng), cameraAt(u, 1.5 - 1.5 * u, 0.1));
  const PosterMeasurement m = s.measure();
  ASSERT_TRUE(m.valid) << m.why;
  EXPECT_TRUE(m.azimuth_fitted) << m.view_spread;
  EXPECT_NEAR(m.model.width(), 0.9, 1e-6);
  EXPECT_NEAR(m.model.height(), 0.9, 1e-6);
  for (int i = 0; i < 4; ++i) EXPECT_LT((m.corners_odom[i] - P[i]).norm(), 1e-6);
  // the plane as a camera sees it: nᵀX = d, the normal from the cameras to the poster
  EXPECT_LT((m.plane_odom.n - Vec3::UnitX()).norm(), 1e-6);
  EXPECT_NEAR(m.plane_odom.d, kCentre.x(), 1e-6);
  // the model's corners in the poster's frame: TL up and left
  EXPECT_LT(m.model.corners[0].x(), 0);
  EXPECT_LT(m.model.corners[0].y(), 0);
  // no residual: the sigma is the assumed half-pixel floor's
  EXPECT_LT(m.scale_sigma, 0.02);
}

TEST(PosterStructure, HeadOnTheAzimuthIsHeldFacingTheCameras) {
  // straight at the poster: its azimuth is not fitted (only the foreshortening of its sides
  // would tell it, which drifting corners decide instead); facing the cameras, exact here
  const auto P = posterCorners(Vec3(6.44, 0.0, 0.9), 0.558, 0.735);
  PosterStructure s;
  std::mt19937 rng(2);
  for (double x = 0; x <= 1.0 + 1e-9; x += 0.05) s.addView(project(P, cameraAt(x, 0, 0), 0.0, rng), cameraAt(x, 0, 0));
  const PosterMeasurement m = s.measure();
  ASSERT_TRUE(m.valid) << m.why;
  EXPECT_FALSE(m.azimuth_fitted);
  EXPECT_NEAR(m.model.width(), 0.558, 1e-6);
  EXPECT_NEAR(m.model.height(), 0.735, 1e-6);
  EXPECT_LT((m.plane_odom.n - Vec3::UnitX()).norm(), 1e-9);
}

TEST(PosterStructure, SigmaSaysHowFarTheSizeIsOff) {
  // 0.5 px of corner noise, 1-3 m of approach from 7 m: the measured size is as far from
  // the truth as its sigma says (about 95 % within 2 sigma over 60 trials)
  const auto P = posterCorners(kCentre, 1.05, 0.7);
  int within2 = 0, n = 0;
  double mean_sigma = 0;
  PosterStructureParams pp;
  pp.scale_sigma_floor = 0.0;  // the noise's sigma alone
  for (int trial = 0; trial < 60; ++trial) {
    std::mt19937 rng(100 + trial);
    PosterStructure s(pp);
    for (const auto& T : approach(1.0 + (trial % 3))) s.addView(project(P, T, 0.5, rng), T);
    const PosterMeasurement m = s.measure();
    ASSERT_TRUE(m.valid) << m.why;
    const double k = std::sqrt(m.model.area() / (1.05 * 0.7));
    within2 += std::abs(k - 1) <= 2 * m.scale_sigma;
    mean_sigma += m.scale_sigma / 60;
    ++n;
  }
  std::printf("measured size within 2 sigma in %d of %d trials, mean sigma %.1f %%\n", within2, n, 100 * mean_sigma);
  EXPECT_GE(within2, 52);
  EXPECT_LT(mean_sigma, 0.02);  // well below max_sigma after a metre or more
}

TEST(PosterStructure, AMisTrackedViewIsLeftOut) {
  // three views of 40 mis-tracked (the poster 30 % too large, as ESM gives on a frame it
  // lost): left out, the size as without them; kept, they pull it
  const auto P = posterCorners(kCentre, 0.9, 0.9);
  auto measure = [&](double gate) {
    PosterStructureParams pp;
    pp.outlier_gate = gate;
    PosterStructure s(pp);
    std::mt19937 rng(7);
    int k = 0;
    for (const auto& T : approach(2.0)) {
      auto x = project(P, T, 0.5, rng);
      if (k == 10 || k == 20 || k == 30) {
        Vec2 m = Vec2::Zero();
        for (const auto& c : x) m += c / 4.0;
        for (auto& c : x) c = m + 1.3 * (c - m);
      }
      s.addView(x, T);
      ++k;
    }
    return s.measure();
  };
  const PosterMeasurement robust = measure(PosterStructureParams{}.outlier_gate), plain = measure(1e9);
  ASSERT_TRUE(robust.valid && plain.valid);
  std::printf("height %.3f m with the gate (%d views left out), %.3f m without\n", robust.model.height(), robust.outliers,
              plain.model.height());
  EXPECT_EQ(robust.outliers, 3);
  EXPECT_NEAR(robust.model.height(), 0.9, 0.01);
  EXPECT_GT(std::abs(plain.model.height() - 0.9), std::abs(robust.model.height() - 0.9));
}

TEST(PosterStructure, NoBaselineNoSize) {
  const auto P = posterCorners(kCentre, 0.9, 0.9);
  std::mt19937 rng(2);
  PosterStructure turning;  // turning on the spot: no parallax
  for (int k = 0; k < 20; ++k) turning.addView(project(P, cameraAt(0, 0, 0.01 * k), 0.0, rng), cameraAt(0, 0, 0.01 * k));
  EXPECT_EQ(turning.views(), 1);
  const PosterMeasurement m = turning.measure();
  EXPECT_FALSE(m.valid);
  EXPECT_NE(m.why.find("moved"), std::string::npos) << m.why;
  PosterStructure s;  // 20 cm: below min_baseline
  for (const auto& T : approach(0.2)) s.addView(project(P, T, 0.0, rng), T);
  EXPECT_FALSE(s.measure().valid);
  EXPECT_FALSE(s.addView({Vec2(0, 0)}, cameraAt(1, 0, 0)));  // three corners short
}

TEST(PosterSize, GivenSizeKeptWhenRightReplacedWhenWrong) {
  const auto P = posterCorners(kCentre, 0.9, 0.9);
  for (const double factor : {1.0, 1.5, 0.6}) {
    PosterSize size(Vec2(0.9 * factor, 0.9 * factor), PosterSizeParams{});
    EXPECT_EQ(size.source(), SizeSource::kGiven);
    EXPECT_NEAR(size.model()->width(), 0.9 * factor, 1e-12);
    std::mt19937 rng(3);
    std::vector<std::string> events;
    for (const auto& T : approach(2.5)) {
      const std::string e = size.addView(project(P, T, 0.5, rng), T);
      if (!e.empty()) events.push_back(e);
    }
    if (factor == 1.0) {
      EXPECT_EQ(size.source(), SizeSource::kGiven);
      EXPECT_TRUE(events.empty()) << events.front();
      EXPECT_NEAR(size.model()->width(), 0.9, 1e-12);
    } else {
      EXPECT_EQ(size.source(), SizeSource::kCorrected);
      ASSERT_EQ(events.size(), 1u);
      EXPECT_NE(events[0].find("given as"), std::string::npos) << events[0];
      EXPECT_NE(events[0].find("measured scale is used"), std::string::npos) << events[0];
      EXPECT_NEAR(size.model()->width(), 0.9, 0.03) << events[0];
      EXPECT_NEAR(size.model()->height(), 0.9, 0.03);
    }
  }
}

TEST(PosterSize, OneWrongMeasurementDoesNotReplaceAGivenSize) {
  // the height measured on a single early view set may be off; persist measurements in a
  // row must disagree: here the poster is right, the odometry jumps once by 30 cm forward
  // (a bad bridge), the size stays the given one
  const auto P = posterCorners(kCentre, 0.9, 0.9);
  PosterSize size(Vec2(0.9, 0.9), PosterSizeParams{});
  std::mt19937 rng(5);
  std::vector<std::string> events;
  int k = 0;
  for (const auto& T : approach(2.5)) {
    Pose3 believed = T;
    if (k++ > 20) believed.translation().x() += 0.3;
    const std::string e = size.addView(project(P, T, 0.5, rng), believed);
    if (!e.empty()) events.push_back(e);
  }
  EXPECT_TRUE(size.source() == SizeSource::kGiven) << (events.empty() ? "" : events.back());
}

TEST(PosterSize, MeasuredWhenNotGiven) {
  const auto P = posterCorners(kCentre, 1.05, 0.7);
  PosterSize size(std::nullopt, PosterSizeParams{});
  EXPECT_EQ(size.source(), SizeSource::kUnknown);
  EXPECT_FALSE(size.model());
  EXPECT_EQ(size.scaleSigma(), 1.0);
  std::mt19937 rng(4);
  std::vector<std::string> events;
  for (const auto& T : approach(2.5)) {
    const std::string e = size.addView(project(P, T, 0.5, rng), T);
    if (!e.empty()) events.push_back(e);
  }
  EXPECT_EQ(size.source(), SizeSource::kMeasured);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NE(events[0].find("measured"), std::string::npos);
  ASSERT_TRUE(size.model());
  EXPECT_NEAR(size.model()->width(), 1.05, 0.03);
  EXPECT_NEAR(size.model()->height(), 0.70, 0.03);
  EXPECT_LT(size.scaleSigma(), PosterSizeParams{}.max_sigma);
}

TEST(PosterSize, BadSizesAndParametersAreRefused) {
  EXPECT_THROW(PosterSize(Vec2(0.0, 0.5), PosterSizeParams{}), std::invalid_argument);
  EXPECT_THROW(PosterSize(Vec2(std::nan(""), 0.5), PosterSizeParams{}), std::invalid_argument);
  PosterSizeParams p;
  p.max_sigma = 0.3;  // above the tolerance: a size could be replaced by one as doubtful
  EXPECT_THROW(PosterSize(std::nullopt, p), std::invalid_argument);
}
