// Posters vs_nav was never tuned on (opencv-doc's pictures on a wall of clutter,
// wall_views.h): found where they are wholly in view, nothing found with the poster taken
// down; the appearance check that lets a detection stand on few inliers; the keypoint cap
// spread over a grid so that clutter cannot take it all.
#include <algorithm>
#include <cstdio>
#include <utility>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "views.h"
#include "wall_views.h"
#include "vs_nav_perception/appearance.h"
#include "vs_nav_perception/detector.h"

using namespace vs_nav_perception;
using namespace vs_nav_perception::testing;


TEST(Appearance, ConfirmsThePosterWhereGPutsItAndNothingElse) {
  // the apple (large smooth areas) 3 m from the goal, seen at an angle under other lighting:
  // high where the true G puts it; low 25 px beside it and with the poster taken down
  const NaturalPoster apple = naturalPosters()[0];
  WallScene scene(apple, 0.6, 1.45, true, 7), bare(apple, 0.6, 1.45, false, 7);
  const WallView ref = scene.reference();
  const ViewPose pose{-2.5, 0.8, -0.2};
  const WallView v = scene.view(pose, 0.75, 15, 0.5, 2.0, 3), b = bare.view(pose, 0.75, 15, 0.5, 2.0, 3);
  const Mat3 G = homographyFromCorners(ref.truth, v.truth);
  Mat3 beside = G;
  beside.row(0) += 25 * G.row(2);  // the image of the poster 25 px to the right
  const AppearanceScore right = appearanceScore(ref.image, ref.truth, G, v.image);
  const AppearanceScore wrong = appearanceScore(ref.image, ref.truth, beside, v.image);
  const AppearanceScore down = appearanceScore(ref.image, ref.truth, G, b.image);
  std::printf("NCC: %.2f where the poster is (%.0f px wide), %.2f 25 px beside, %.2f with it taken down\n", right.ncc,
              v.width_px, wrong.ncc, down.ncc);
  ASSERT_TRUE(right.reason.empty()) << right.reason;
  EXPECT_GT(right.ncc, 0.8);
  EXPECT_NEAR(right.visible, 1.0, 1e-9);
  EXPECT_LT(wrong.ncc, 0.5);
  EXPECT_LT(down.ncc, 0.5);
  // half out of the image: computed on what is inside; wholly out: refused, saying why
  Mat3 out = G;
  out.row(0) += 2000 * G.row(2);
  EXPECT_FALSE(appearanceScore(ref.image, ref.truth, out, v.image).reason.empty());
  EXPECT_FALSE(appearanceScore(cv::Mat(), ref.truth, G, v.image).reason.empty());
}

TEST(Detector, FewInliersStandOnlyWhenTheAppearanceConfirms) {
  // a real view of an unseen poster; then the same with min_inliers just above its inliers:
  // found only through the appearance (verified), and refused, saying so, where the
  // appearance must be perfect
  const NaturalPoster building = naturalPosters()[1];
  WallScene scene(building, 0.6, 1.45, true, 7);
  const WallView ref = scene.reference();
  const WallView v = scene.view(ViewPose{-2.0, -0.5, 0.15}, 1.1, -10, 0.5, 2.0, 9);
  DetectorParams p;
  p.coarse_first = false;  // one search: its inlier count is the one min_inliers is set against
  const Detection plain = LandmarkDetector(ref.image, ref.truth, p).detect(v.image, scene.K());
  ASSERT_TRUE(plain.found) << plain.reason;
  EXPECT_FALSE(plain.verified);
  EXPECT_GT(plain.ncc, p.min_ncc);
  p.min_inliers = plain.inliers + 1;
  p.verified_min_inliers = 4;
  const Detection verified = LandmarkDetector(ref.image, ref.truth, p).detect(v.image, scene.K());
  ASSERT_TRUE(verified.found) << verified.reason;
  EXPECT_TRUE(verified.verified);
  EXPECT_LT(quadError(verified.corners, v.truth), 2.0);
  p.min_ncc = 1.0;  // nothing real is that perfect
  const Detection refused = LandmarkDetector(ref.image, ref.truth, p).detect(v.image, scene.K());
  EXPECT_FALSE(refused.found);
  EXPECT_NE(refused.reason.find("the appearance does not confirm (NCC"), std::string::npos) << refused.reason;
  // fromMatches has no image to look at: such a candidate is not found
  p.min_ncc = 0.5;
  LandmarkDetector det(ref.image, ref.truth, p);
  std::vector<Vec2> a, b;
  det.match(v.image, a, b);
  const Detection blind = det.fromMatches(a, b, scene.K(), 640, 480);
  EXPECT_FALSE(blind.found);
  EXPECT_TRUE(blind.candidate);
  EXPECT_NE(blind.reason.find("appearance not checked"), std::string::npos) << blind.reason;
  std::printf("%d inliers; min_inliers %d: verified at NCC %.2f; refused at min_ncc 1: %s\n", plain.inliers,
              p.min_inliers, verified.ncc, refused.reason.c_str());
}

TEST(UnseenPosters, FoundWhereWhollyInViewAndNothingWithThePosterTakenDown) {
  // every poster of the set, 6 views each where it is wholly in view and >= 80 px wide: found
  // with corners within a pixel or so (a detection more than 10 px off is a false one); the
  // same poses with the poster taken down: nothing found, ever
  int found = 0, views = 0, wrong = 0, negatives_found = 0;
  for (const auto& poster : naturalPosters()) {
    WallScene scene(poster, 0.6, 1.45, true, 7), bare(poster, 0.6, 1.45, false, 7);
    const WallView ref = scene.reference();
    const LandmarkDetector det(ref.image, ref.truth, DetectorParams{});
    std::vector<double> err;
    int here = 0;
    const auto vs = wallViews(scene, 6, 80, 21);
    ASSERT_EQ(vs.size(), 6u) << poster.name;
    for (const auto& v : vs) {
      const Detection d = det.detect(v.image, scene.K());
      if (d.found && quadError(d.corners, v.truth) > 10) ++wrong;
      else if (d.found) ++here, err.push_back(quadError(d.corners, v.truth));
      const Detection n = det.detect(bare.view(v.pose, 1.0, 0.0, 0.0, 2.0, 5).image, scene.K());
      negatives_found += n.found;
    }
    std::sort(err.begin(), err.end());
    std::printf("%-18s %d/6 found, corner error median %.2f px\n", poster.name.c_str(), here,
                err.empty() ? -1.0 : err[err.size() / 2]);
    EXPECT_GE(here, 5) << poster.name << " (" << poster.kind << ")";
    // (ESM's refinement puts the corners within half a pixel or so, the low-contrast poster's too)
    if (!err.empty()) EXPECT_LT(err[err.size() / 2], 0.75) << poster.name;
    found += here;
    views += int(vs.size());
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(negatives_found, 0);
  EXPECT_GE(found, views - 2);
}

TEST(Detector, ANearPosterIsFoundAtHalfResolutionAFaintOneAtFull) {
  // coarse_first: near, the half-resolution search finds the poster (SIFT on a quarter of the
  // pixels) and ESM puts the corners at full resolution; a faint poster's half image has too
  // little of it and the full-resolution search finds it. Either way the corners are sub-pixel.
  const NaturalPoster butterfly = naturalPosters()[3];
  WallScene scene(butterfly, 0.6, 1.45, true, 7);
  const WallView ref = scene.reference();
  const LandmarkDetector det(ref.image, ref.truth, DetectorParams{});
  DetectorParams full_only;
  full_only.coarse_first = false;
  const LandmarkDetector full(ref.image, ref.truth, full_only);
  const WallView near = scene.view(ViewPose{-1.2, 0.1, 0.05}, 1.0, 0.0, 0.5, 1.5, 3);
  const Detection a = det.detect(near.image, scene.K()), a_full = full.detect(near.image, scene.K());
  ASSERT_TRUE(a.found && a_full.found) << a.reason << " / " << a_full.reason;
  EXPECT_TRUE(a.at_half_resolution);
  EXPECT_FALSE(a_full.at_half_resolution);
  EXPECT_TRUE(a.refined);
  EXPECT_LT(a.keypoints, a_full.keypoints);  // its keypoints: the half image's
  EXPECT_LT(quadError(a.corners, near.truth), 0.5);
  EXPECT_LT(quadError(a.corners, a_full.corners), 0.3);
  // the low-contrast poster, far: its half image holds too few of its keypoints
  const NaturalPoster low = naturalPosters()[2];
  WallScene faint(low, 0.6, 1.45, true, 7);
  const LandmarkDetector det_faint(faint.reference().image, faint.reference().truth, DetectorParams{});
  int found_full = 0, n = 0;
  for (const auto& v : wallViews(faint, 12, 80, 5)) {
    const Detection d = det_faint.detect(v.image, faint.K());
    if (!d.found) continue;
    ++n;
    EXPECT_LT(quadError(d.corners, v.truth), 1.0) << "half " << d.at_half_resolution << " inliers " << d.inliers << " of "
                                                   << d.matches << " ncc " << d.ncc << " refined " << d.refined << " shift "
                                                   << d.refine_shift << " verified " << d.verified << " width "
                                                   << std::sqrt(quadArea(v.truth));
    found_full += !d.at_half_resolution;
  }
  std::printf("near: %d keypoints at half resolution (%d at full), %.2f px; faint views: %d found, %d of them at full\n",
              a.keypoints, a_full.keypoints, quadError(a.corners, near.truth), n, found_full);
  EXPECT_GE(n, 1);
  EXPECT_GE(found_full, 1);
}

TEST(UnseenPosters, EsmRefinementCorrectsImpreciseKeypoints) {
  // the low-contrast poster: its keypoints sit imprecisely (RANSAC's corners a pixel or more
  // off, some views 3-7 px); ESM against the reference region takes them to sub-pixel
  const NaturalPoster low = naturalPosters()[2];
  WallScene scene(low, 0.6, 1.45, true, 7);
  const WallView ref = scene.reference();
  DetectorParams raw;
  raw.refine = false;
  raw.coarse_first = false;
  const LandmarkDetector refined(ref.image, ref.truth, DetectorParams{}), plain(ref.image, ref.truth, raw);
  std::vector<double> e_refined, e_plain;
  int n_refined = 0;
  for (const auto& v : wallViews(scene, 10, 80, 33)) {
    const Detection a = refined.detect(v.image, scene.K()), b = plain.detect(v.image, scene.K());
    if (!a.found || !b.found) continue;
    e_refined.push_back(quadError(a.corners, v.truth));
    e_plain.push_back(quadError(b.corners, v.truth));
    n_refined += a.refined;
    EXPECT_FALSE(b.refined);
    EXPECT_GT(a.ncc, 0.5);
  }
  ASSERT_GE(e_refined.size(), 6u);
  std::sort(e_refined.begin(), e_refined.end());
  std::sort(e_plain.begin(), e_plain.end());
  const double m_refined = e_refined[e_refined.size() / 2], m_plain = e_plain[e_plain.size() / 2];
  std::printf("low contrast: corner error median %.2f px refined (%d/%zu), %.2f px RANSAC's; worst %.2f / %.2f px\n",
              m_refined, n_refined, e_refined.size(), m_plain, e_refined.back(), e_plain.back());
  EXPECT_GE(n_refined, int(e_refined.size()) - 1);
  EXPECT_LT(m_refined, 0.75);
  EXPECT_LT(m_refined, 0.7 * m_plain);
  EXPECT_LT(e_refined.back(), e_plain.back());
  // a refinement that moves a corner further than refine/max_shift is refused: RANSAC's G stays
  DetectorParams tight;
  tight.refine_max_shift = 1e-4;
  const LandmarkDetector strict(ref.image, ref.truth, tight);
  const WallView v = wallViews(scene, 1, 80, 33).front();
  const Detection a = strict.detect(v.image, scene.K()), b = plain.detect(v.image, scene.K());
  ASSERT_TRUE(a.found && b.found);
  EXPECT_FALSE(a.refined);
  EXPECT_GT(a.refine_shift, 1e-4);
  EXPECT_LT((a.G - b.G).norm(), 1e-9);
}

TEST(Keypoints, TheGridGivesEveryCellItsShareFirst) {
  // 400 strong keypoints in the top-left cell, 40 weak ones spread elsewhere: a cap of 100
  // keeps only the strong ones; spread over a 2 x 2 grid each cell gets up to 25 first
  std::vector<cv::KeyPoint> k;
  for (int i = 0; i < 400; ++i) k.emplace_back(cv::Point2f(10.0f + i % 20, 10.0f + i / 20), 3.0f, -1, 100.0f + i);
  for (int i = 0; i < 40; ++i) k.emplace_back(cv::Point2f(400.0f + i, 300.0f - 200 * (i % 2)), 3.0f, -1, 1.0f + i);
  const auto plain = spreadKeypoints(k, cv::Size(640, 480), 0, 100);
  EXPECT_EQ(plain.size(), k.size());  // grid 0: untouched
  const auto spread = spreadKeypoints(k, cv::Size(640, 480), 2, 100);
  ASSERT_EQ(spread.size(), 100u);
  int weak = 0;
  for (const auto& p : spread) weak += p.response < 100;
  EXPECT_EQ(weak, 40);  // all of them: their cells' shares (25 each) hold them
  const auto few = spreadKeypoints(k, cv::Size(640, 480), 2, 1000);
  EXPECT_EQ(few.size(), k.size());  // under the cap: everything
}

TEST(UnseenPosters, AGridKeepsALowCapFromBeingCrowdedOut) {
  // the low-contrast poster over clutter, >= 80 px wide, 500 keypoints a frame: the strongest
  // overall are the clutter's and the poster is mostly lost; the same cap spread over a
  // 4 x 4 grid finds it (./vsnav bench perception natural --max-features 500 [--grid 4])
  const NaturalPoster low = naturalPosters()[2];
  WallScene scene(low, 0.6, 1.45, true, 7);
  const WallView ref = scene.reference();
  DetectorParams capped;
  capped.max_features = 500;
  DetectorParams spread = capped;
  spread.keypoint_grid = 4;
  const LandmarkDetector a(ref.image, ref.truth, capped), b(ref.image, ref.truth, spread);
  int found_capped = 0, found_spread = 0, n = 0;
  for (const auto& v : wallViews(scene, 8, 80, 21)) {
    ++n;
    const Detection da = a.detect(v.image, scene.K()), db = b.detect(v.image, scene.K());
    found_capped += da.found && quadError(da.corners, v.truth) < 10;
    found_spread += db.found && quadError(db.corners, v.truth) < 10;
  }
  std::printf("low contrast, 500 keypoints: %d/%d found, with a 4 x 4 grid %d/%d\n", found_capped, n,
              found_spread, n);
  ASSERT_EQ(n, 8);
  EXPECT_GE(found_spread, n - 1);
  EXPECT_LE(found_capped + 3, found_spread);
}

TEST(Appearance, RealPhotographsScoreWellAboveTheThreshold) {
  // real pairs (opencv-doc): the box found in box_in_scene.png, graf1 in graf3 (40 deg
  // viewpoint), general viewpoints so 4-point: their true detections' NCC (0.81-0.82 here)
  // is what a real camera gives, against the 0.5 the few-inlier detections need
  const Intrinsics K = Intrinsics::centred(500, 800, 640);
  DetectorParams p;
  p.ransac.method = HomographyMethod::kFourPoint;
  for (const auto& [ref, img] : {std::pair<const char*, const char*>{"box.png", "box_in_scene.png"},
                                 std::pair<const char*, const char*>{"graf1.png", "graf3.png"}}) {
    const cv::Mat r = cv::imread(openCvDocData() + ref, cv::IMREAD_GRAYSCALE),
                  c = cv::imread(openCvDocData() + img, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(r.empty() || c.empty()) << "opencv-doc's " << ref << " / " << img << " missing";
    const Detection d = LandmarkDetector(r, Quad{}, p).detect(c, K);
    ASSERT_TRUE(d.found) << ref << ": " << d.reason;
    std::printf("%s in %s: %d inliers, NCC %.2f\n", ref, img, d.inliers, d.ncc);
    EXPECT_GT(d.ncc, 0.7) << ref;
  }
}
