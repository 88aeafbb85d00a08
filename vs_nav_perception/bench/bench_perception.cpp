// ./vsnav bench perception: detection (ms per stage, success rate and corner error over
// rendered views of the shipped worlds, 2-point vs 4-point), RANSAC hypotheses and time to
// success at 50/70/80 % outliers, and ESM tracking (ms per frame, accuracy) on an approach.
// One thread (cv::setNumThreads(1)). Prints figures; asserts nothing.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "../test/views.h"
#include "../test/wall_views.h"
#include "vs_nav_perception/detector.h"
#include "vs_nav_perception/tracker.h"
#include "vs_nav_common/cli.h"

#include <visp3/core/vpImageConvert.h>
#include <visp3/tt/vpTemplateTrackerSSDESM.h>
#include <visp3/tt/vpTemplateTrackerWarpHomographySL3.h>

using namespace vs_nav_perception;
using namespace vs_nav_perception::testing;
using Clock = std::chrono::steady_clock;
namespace cli = vs_nav_common::cli;

namespace {

double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
}

struct View {
  cv::Mat image;
  Quad truth;
};

/// Robot poses 2.5-6 m from the poster, looking at it within +-15 degrees, keeping those
/// where the poster is wholly in view and at least 80 px wide.
std::vector<View> views(PosterScene& scene, int n, unsigned seed) {
  const auto& p = scene.world().posters[0];
  const Eigen::Vector2d c(p.center.x(), p.center.y()), normal(std::cos(p.yaw), std::sin(p.yaw));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> D(2.5, 6.0), A(-0.9, 0.9), Y(-0.26, 0.26);
  std::vector<View> out;
  while (static_cast<int>(out.size()) < n) {
    const double d = D(rng), a = A(rng);
    const Eigen::Vector2d dir(normal.x() * std::cos(a) - normal.y() * std::sin(a),
                              normal.x() * std::sin(a) + normal.y() * std::cos(a));
    const Eigen::Vector2d pos = c + d * dir;
    const double yaw = std::atan2(-dir.y(), -dir.x()) + Y(rng);
    if (vs_nav_sim::signedDistance(scene.world(), pos) < 0.35) continue;  // inside or touching something
    View v;
    if (!scene.corners(pos.x(), pos.y(), yaw, v.truth)) continue;
    bool ok = (v.truth[1] - v.truth[0]).norm() >= 80;
    for (const auto& q : v.truth) ok = ok && q.x() >= 0 && q.y() >= 0 && q.x() <= 639 && q.y() <= 479;
    if (!ok || scene.occluded(pos.x(), pos.y(), yaw)) continue;  // another obstacle hides it
    v.image = scene.render(pos.x(), pos.y(), yaw);
    out.push_back(std::move(v));
  }
  return out;
}

void detection(const char* world, int n) {
  PosterScene scene(std::string(VS_NAV_SIM_WORLDS) + "/" + world + ".yaml");
  const auto& p = scene.world().posters[0];
  // the goal: 1.45 m in front of the poster
  const double gx = p.center.x() + 1.45 * std::cos(p.yaw), gy = p.center.y() + 1.45 * std::sin(p.yaw);
  const cv::Mat ref = scene.render(gx, gy, p.yaw + M_PI);
  Quad region;
  scene.corners(gx, gy, p.yaw + M_PI, region);
  const auto vs = views(scene, n, 3);
  for (HomographyMethod m : {HomographyMethod::kTwoPoint, HomographyMethod::kFourPoint}) {
    DetectorParams params;
    params.ransac.method = m;
    LandmarkDetector det(ref, region, params);
    std::vector<double> err, t_feat, t_match, t_ransac, t_total;
    int found = 0, hidden = 0;
    for (const auto& v : vs) {
      const Detection d = det.detect(v.image, scene.K());
      t_feat.push_back(d.ms_features);
      t_match.push_back(d.ms_matching);
      t_ransac.push_back(d.ms_ransac);
      t_total.push_back(d.ms_total);
      if (!d.found) continue;
      double e = 0;
      for (int k = 0; k < 4; ++k) e += (d.corners[k] - v.truth[k]).norm() / 4;
      if (e > 10) {  // found elsewhere: count as a miss
        ++hidden;
        continue;
      }
      ++found;
      err.push_back(e);
    }
    std::printf("  %-18s %s: found %3d/%zu (%.0f %%), %d wrong; corner error median %.2f px, p90 %.2f px; "
                "ms median: SIFT %.0f, matching %.1f, RANSAC %.2f, total %.0f (p90 %.0f)\n",
                world, m == HomographyMethod::kTwoPoint ? "2-point" : "4-point", found, vs.size(),
                100.0 * found / vs.size(), hidden, pct(err, 0.5), pct(err, 0.9), pct(t_feat, 0.5), pct(t_match, 0.5),
                pct(t_ransac, 0.5), pct(t_total, 0.5), pct(t_total, 0.9));
  }
}

void ransac() {
  const Intrinsics K = Intrinsics::centred(554, 640, 480);
  std::printf("RANSAC to the first hypothesis that reaches the final consensus (200 matches, 0.7 px noise, 100 trials):\n");
  for (double outliers : {0.5, 0.7, 0.8}) {
    for (HomographyMethod m : {HomographyMethod::kTwoPoint, HomographyMethod::kFourPointLoop}) {
      std::vector<double> hyp, us;
      int ok = 0;
      for (int t = 0; t < 100; ++t) {
        std::mt19937 rng(1000 + t);
        std::uniform_real_distribution<double> A(-0.6, 0.6), D(1.0, 5.0), Yw(-0.4, 0.4), T(-0.8, 0.8), Ux(0, 639),
            Uy(0, 479), U01(0, 1);
        std::normal_distribution<double> N(0, 0.7);
        const double a = A(rng);
        Plane pl;
        pl.n = Vec3(std::sin(a), 0, std::cos(a));
        pl.d = D(rng);
        const Mat3 G = constrainedG(K, Yw(rng), T(rng), T(rng), pl);
        std::vector<Vec2> m1, m2;
        while (m1.size() < 200) {
          const Vec2 q(Ux(rng), Uy(rng));
          if (U01(rng) < outliers) {
            m1.push_back(q);
            m2.emplace_back(Ux(rng), Uy(rng));
            continue;
          }
          double w;
          const Vec2 r = transfer(G, q, &w);
          if (w <= 0) continue;
          m1.push_back(q);
          m2.push_back(r + Vec2(N(rng), N(rng)));
        }
        RansacParams p;
        p.method = m;
        p.max_iterations = 100000;
        p.seed = t + 1;
        const auto t0 = Clock::now();
        const auto r = estimateHomography(m1, m2, K, p);
        us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        hyp.push_back(r.first_success + 1);
        ok += r.found && cornerError(r.G, G, {Vec2(100, 100), Vec2(540, 100), Vec2(540, 380), Vec2(100, 380)}) < 2;
      }
      std::printf("  %2.0f %% outliers, %s: success %3d %%, hypotheses to success median %6.0f (p90 %6.0f), "
                  "whole RANSAC median %7.0f us\n",
                  100 * outliers, m == HomographyMethod::kTwoPoint ? "2-point" : "4-point", ok, pct(hyp, 0.5),
                  pct(hyp, 0.9), pct(us, 0.5));
    }
  }
}

/// Posters never tuned on (opencv-doc's pictures on a wall of clutter, wall_views.h): found
/// / views where the poster is >= 80 px wide and 60-80 px, the corner error, detections
/// elsewhere, and detections on the wall with the poster taken down.
void naturalPosters(const DetectorParams& params, int n) {
  int all_found = 0, all_views = 0, all_wrong = 0, all_negative_found = 0, all_negatives = 0;
  for (const auto& poster : testing::naturalPosters()) {
    WallScene scene(poster, 0.6, 1.45, true, 7);
    WallScene bare(poster, 0.6, 1.45, false, 7);
    const WallView ref = scene.reference();
    LandmarkDetector det(ref.image, ref.truth, params);
    const auto vs = wallViews(scene, n, 60, 11);
    std::vector<double> err, ms, ncc, negative_ncc;
    int found = 0, views = 0, small_found = 0, small = 0, wrong = 0, negative_found = 0, verified = 0;
    for (const auto& v : vs) {
      const Detection d = det.detect(v.image, scene.K());
      ms.push_back(d.ms_total);
      const bool big = v.width_px >= 80;
      views += big;
      small += !big;
      if (!d.found) continue;
      const double e = quadError(d.corners, v.truth);
      if (e > 10) {
        ++wrong;
        continue;
      }
      found += big;
      small_found += !big;
      verified += d.verified;
      err.push_back(e);
      ncc.push_back(d.ncc);
    }
    // the same poses with the poster taken down: nothing may be found
    for (const auto& v : vs) {
      const WallView b = bare.view(v.pose, 1.0, 0.0, 0.0, 2.0, 5);
      const Detection d = det.detect(b.image, scene.K());
      negative_found += d.found;
      if (d.candidate) negative_ncc.push_back(d.ncc);
    }
    std::printf("  %-18s %-48s found %2d/%2d >= 80 px, %2d/%2d 60-80 px; corner error median %.2f px; %d wrong; "
                "%d/%zu found with the poster taken down; %.0f ms median (%d reference keypoints)\n",
                poster.name.c_str(), poster.kind.c_str(), found, views, small_found, small, pct(err, 0.5), wrong,
                negative_found, vs.size(), pct(ms, 0.5), det.referenceKeypoints());
    std::printf("  %-18s %d found through the appearance (fewer than %d inliers); NCC of the found: min %.2f, median "
                "%.2f; %zu candidates with the poster down, NCC max %.2f\n",
                "", verified, params.min_inliers, pct(ncc, 0.0), pct(ncc, 0.5), negative_ncc.size(),
                negative_ncc.empty() ? -1.0 : pct(negative_ncc, 1.0));
    all_found += found;
    all_views += views;
    all_wrong += wrong;
    all_negative_found += negative_found;
    all_negatives += int(vs.size());
  }
  std::printf("  all: %d/%d found >= 80 px (%.0f %%), %d wrong, %d/%d negative views found\n", all_found, all_views,
              100.0 * all_found / std::max(1, all_views), all_wrong, all_negative_found, all_negatives);
}

void tracking(const TrackerParams& tp) {
  PosterScene scene(std::string(VS_NAV_SIM_WORLDS) + "/thesis_experiment.yaml");
  Quad region;
  scene.corners(5.0, 0.0, 0.0, region);
  const cv::Mat reference = toGray(scene.render(5.0, 0.0, 0.0));
  std::vector<cv::Mat> frames;
  std::vector<Quad> truths;
  for (int k = 0; k <= 100; ++k) {
    const double x = 2.0 + 0.028 * k, y = 0.3 * std::sin(0.06 * k), yaw = -0.15 * std::sin(0.06 * k + 0.4);
    Quad truth;
    scene.corners(x, y, yaw, truth);
    frames.push_back(toGray(scene.render(x, y, yaw)));
    truths.push_back(truth);
  }
  std::printf("ESM tracking, 100-frame approach from 3 m to 0.6 m in front of the poster, weaving:\n");
  for (bool anchored : {false, true}) {
    PlanarTracker t(tp);
    if (anchored) t.setReference(reference);
    t.init(frames[0], region, homographyFromCorners(region, truths[0]));
    std::vector<double> ms, err;
    int lost_at = -1;
    for (std::size_t k = 1; k < frames.size(); ++k) {
      const TrackResult r = t.track(frames[k]);
      if (!r.ok) {
        lost_at = int(k);
        std::printf("  tracking lost at frame %d: %s\n", lost_at, r.reason.c_str());
        break;
      }
      ms.push_back(r.ms);
      for (int c = 0; c < 4; ++c) err.push_back((r.corners[c] - truths[k][c]).norm());
    }
    double sq = 0;
    for (double e : err) sq += e * e;
    std::printf("  %-26s %.2f ms per frame median (p90 %.2f); corner RMS error %.3f px, p99 %.3f px\n",
                anchored ? "with the goal's reference" : "frame templates only", pct(ms, 0.5), pct(ms, 0.9),
                std::sqrt(sq / std::max<std::size_t>(1, err.size())), pct(err, 0.99));
  }
}

/// ViSP's plain ESM (SL3, pyramid 2, the template from the first frame, no window, no
/// refresh) on a sequence, beside vs_nav's tracker on the same frames.
struct SequenceFigures {
  std::vector<double> ms, err;
  int iterations = 0, frames = 0, lost_at = -1;
  double rms() const {
    double sq = 0;
    for (double e : err) sq += e * e;
    return err.empty() ? 0.0 : std::sqrt(sq / err.size());
  }
};

void trackingUnseen(const TrackerParams& tp) {
  // an unseen poster (butterfly.jpg) approached from 4.5 to 1.8 m on an arc over clutter, 240 frames
  const auto posters = testing::naturalPosters();
  WallScene scene(posters[3], 0.6, 1.45, true, 7);
  std::vector<WallView> seq;
  for (int k = 0; k < 240; ++k) {
    const double s = k / 239.0, D = 4.5 - 2.7 * s;  // distance to the wall
    const double a = 0.35 * std::cos(M_PI * s);     // the arc: from the side to straight ahead
    ViewPose p{1.45 - D, D * std::tan(a) * 0.5, 0};
    p.yaw = std::atan2(-p.y, 1.45 - p.x) + 0.05 * std::sin(6 * s);
    seq.push_back(scene.view(p, 1.0 + 0.1 * std::sin(3 * s), 0.0, 0.0, 1.5, 100 + k));
  }
  auto run = [&](bool plain) {
    SequenceFigures f;
    PlanarTracker ours(tp);
    vpTemplateTrackerWarpHomographySL3 warp;
    vpTemplateTrackerSSDESM esm(&warp);
    vpImage<unsigned char> I;
    for (int k = 0; k < int(seq.size()); ++k) {
      const WallView& v = seq[k];
      const auto t0 = Clock::now();
      Quad corners;
      if (plain) {
        vpImageConvert::convert(v.image, I);
        if (k == 0) {
          esm.setSampling(2, 2);
          esm.setLambda(0.001);
          esm.setIterationMax(30);
          esm.setPyramidal(2, 0);
          std::vector<vpImagePoint> ip;
          for (int c : {0, 1, 2, 0, 2, 3}) ip.emplace_back(v.truth[c].y(), v.truth[c].x());
          esm.initFromPoints(I, ip, false);
          continue;
        }
        esm.track(I);
        warp.computeCoeff(esm.getp());
        const vpHomography H = warp.getHomography();
        Mat3 W;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) W(i, j) = H[i][j];
        corners = transfer(W, seq[0].truth);
        f.iterations += int(esm.getNbIteration());
      } else {
        if (k == 0) {
          ours.init(v.image, seq[0].truth, Mat3::Identity());
          continue;
        }
        const TrackResult r = ours.track(v.image);
        if (!r.ok) {
          f.lost_at = k;
          break;
        }
        corners = r.corners;
        f.iterations += r.iterations;
      }
      f.ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      for (int c = 0; c < 4; ++c) f.err.push_back((corners[c] - v.truth[c]).norm());
      ++f.frames;
    }
    return f;
  };
  const SequenceFigures mine = run(false), plain = run(true);
  std::printf("ESM tracking of an unseen poster (butterfly.jpg over clutter), 240 frames approaching 4.5 -> 1.8 m on an "
              "arc:\n");
  for (const auto* f : {&mine, &plain})
    std::printf("  %-34s %.2f ms per frame median (p90 %.2f), corner RMS %.3f px, %.1f iterations a frame%s\n",
                f == &mine ? "vs_nav's tracker" : "ViSP's plain ESM (SL3, pyramid 2)", pct(f->ms, 0.5), pct(f->ms, 0.9),
                f->rms(), f->frames ? double(f->iterations) / f->frames : 0.0,
                f->lost_at >= 0 ? (" (lost at frame " + std::to_string(f->lost_at) + ")").c_str() : "");
}

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  std::string only;
  DetectorParams params;
  TrackerParams tracker;
  cli::Command cmd("bench_perception", "[natural | tracking] [options]   (no section: every section)",
                   "Detection over rendered views, RANSAC, the posters never tuned on (natural), ESM tracking beside ViSP's\n"
                   "(tracking); one thread.");
  cmd.add()("section", cli::po::value(&only), "natural or tracking")
      ("feature", cli::po::value(&params.feature)->default_value(params.feature), "natural: the local feature")
      ("max-features", cli::po::value(&params.max_features)->default_value(params.max_features), "natural: keypoints per frame")
      ("grid", cli::po::value(&params.keypoint_grid)->default_value(params.keypoint_grid), "natural: keypoint grid cells a side")
      ("samples", cli::po::value(&tracker.max_sample_points)->default_value(tracker.max_sample_points), "tracking: template samples per level")
      ("iterations", cli::po::value(&tracker.max_iterations)->default_value(tracker.max_iterations), "tracking: ESM iterations per level")
      ("levels", cli::po::value(&tracker.pyramid_levels)->default_value(tracker.pyramid_levels), "tracking: pyramid levels");
  cmd.positional("section");
  cmd.parse(argc, argv);
  if (!only.empty() && only != "natural" && only != "tracking") cmd.fail("unknown section '" + only + "'");
  const std::string bad = validate(params);
  if (!bad.empty()) cmd.fail(bad);
  std::printf("vs_nav_perception benchmark (one thread)\n");
  if (only.empty()) {
    std::printf("detection over rendered views (poster 2.5-6 m away, >= 80 px wide, wholly in view):\n");
    detection("thesis_experiment", 60);
    detection("office", 60);
  }
  if (only == "tracking") {
    const std::string bad_tracker = validate(tracker);
    if (!bad_tracker.empty()) cmd.fail(bad_tracker);
    tracking(tracker);
    trackingUnseen(tracker);
    return 0;
  }
  std::printf("detection of posters never tuned on (opencv-doc pictures on a wall of clutter, 1-6 m from the goal, "
              "lighting, blur, noise), %s, %d keypoints a frame at most (grid %d), with the appearance check (fewer "
              "than min_inliers):\n",
              params.feature.c_str(), params.max_features, params.keypoint_grid);
  naturalPosters(params, 40);
  DetectorParams unverified = params;
  unverified.verified_min_inliers = unverified.min_inliers;
  std::printf("the same without it (min_inliers only):\n");
  naturalPosters(unverified, 40);
  if (only.empty()) {
    ransac();
    tracking(tracker);
    trackingUnseen(tracker);
  }
  return 0;
}
