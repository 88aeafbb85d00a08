// ./vsnav bench features: the thesis's feature study (§1.5.1–1.5.2, Figs. 1.9–1.11) on
// views with true homographies. For each feature: time per frame, time per keypoint, the
// true matches (ratio-test matches within 3 px of the true homography) and their share,
// and whether the whole pipeline (ratio test + constrained 2-point RANSAC + the detector's
// checks) finds the poster, corners within 3 px.
//
// Sequences: opencv-doc's graf1 -> graf3 (real, H1to3p; general viewpoint: 4-point RANSAC),
// and the shipped poster (starry_night_portrait.jpg) over clutter (opencv-doc's
// building.jpg) under planar camera motion, as a robot sees it: scale 1-4x (moving back),
// viewpoint 0-60 deg (round the poster), horizontal motion blur 0-15 px at scale 1.5.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vs_nav_perception/detector.h"
#include "vs_nav_perception/features.h"
#include "vs_nav_common/cli.h"

using namespace vs_nav_perception;
namespace cli = vs_nav_common::cli;

namespace {

const std::string kDoc = "/usr/share/doc/opencv-doc/examples/data/";

struct View {
  std::string sequence;
  double step;     ///< scale factor, degrees or blur px
  cv::Mat gray;
  cv::Matx33d H;   ///< reference -> this view, pixels
};

struct Sequence {
  std::string name, unit;
  cv::Mat reference;
  Quad region;
  Intrinsics K;
  bool planar;  ///< planar camera motion: the constrained 2-point model holds
  std::vector<View> views;
};

Vec2 apply(const cv::Matx33d& H, const Vec2& p) {
  const cv::Vec3d q = H * cv::Vec3d(p.x(), p.y(), 1.0);
  return Vec2(q[0] / q[2], q[1] / q[2]);
}

/// The poster's corners seen by a camera at C (reference frame) turned `yaw` about its y axis.
std::vector<cv::Point2f> seen(const Intrinsics& K, const std::vector<cv::Vec3d>& corners, const cv::Vec3d& C, double yaw) {
  const cv::Matx33d R(std::cos(yaw), 0, std::sin(yaw), 0, 1, 0, -std::sin(yaw), 0, std::cos(yaw));  // camera axes
  std::vector<cv::Point2f> out;
  for (const auto& X : corners) {
    const cv::Vec3d x = R.t() * (X - C);
    out.emplace_back(static_cast<float>(K.fx * x[0] / x[2] + K.cx), static_cast<float>(K.fy * x[1] / x[2] + K.cy));
  }
  return out;
}

cv::Mat composite(const cv::Mat& clutter, const cv::Mat& poster, const std::vector<cv::Point2f>& at) {
  const std::vector<cv::Point2f> src{{0, 0}, {float(poster.cols - 1), 0}, {float(poster.cols - 1), float(poster.rows - 1)},
                                     {0, float(poster.rows - 1)}};
  const cv::Mat H = cv::getPerspectiveTransform(src, at);
  cv::Mat warped, mask;
  cv::warpPerspective(poster, warped, H, clutter.size(), cv::INTER_AREA);
  cv::warpPerspective(cv::Mat(poster.size(), CV_8UC1, cv::Scalar(255)), mask, H, clutter.size(), cv::INTER_NEAREST);
  cv::Mat out = clutter.clone();
  warped.copyTo(out, mask);
  return out;
}

Sequence graf() {
  Sequence s{"graf1->graf3 (real)", "", cv::imread(kDoc + "graf1.png", cv::IMREAD_GRAYSCALE), {}, {}, false, {}};
  const cv::Mat cur = cv::imread(kDoc + "graf3.png", cv::IMREAD_GRAYSCALE);
  cv::FileStorage fs(kDoc + "H1to3p.xml", cv::FileStorage::READ);
  cv::Mat H;
  fs.getFirstTopLevelNode() >> H;
  if (s.reference.empty() || cur.empty() || H.empty()) throw std::runtime_error("opencv-doc's graf1/graf3/H1to3p missing");
  s.K = Intrinsics{800, 800, (s.reference.cols - 1) / 2.0, (s.reference.rows - 1) / 2.0, s.reference.cols, s.reference.rows};
  // the painting's central part (the whole image's corners are extrapolated far by graf3's H)
  const double w = s.reference.cols, h = s.reference.rows;
  s.region = {Vec2(0.2 * w, 0.2 * h), Vec2(0.8 * w, 0.2 * h), Vec2(0.8 * w, 0.8 * h), Vec2(0.2 * w, 0.8 * h)};
  s.views.push_back({s.name, 0, cur, cv::Matx33d(H)});
  return s;
}

/// The shipped poster over clutter, planar camera motion.
std::vector<Sequence> posterSequences(const std::string& poster_file) {
  cv::Mat poster = cv::imread(poster_file, cv::IMREAD_GRAYSCALE);
  cv::Mat clutter = cv::imread(kDoc + "building.jpg", cv::IMREAD_GRAYSCALE);
  if (poster.empty() || clutter.empty()) throw std::runtime_error("the poster or opencv-doc's building.jpg is missing");
  cv::resize(clutter, clutter, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
  const Intrinsics K{554, 554, 319.5, 239.5, 640, 480};
  // the reference: the poster 280 px wide, straight ahead (the goal)
  const double W = 0.56, Hh = W * poster.rows / poster.cols, d0 = K.fx * W / 280.0;
  const std::vector<cv::Vec3d> corners{{-W / 2, -Hh / 2, d0}, {W / 2, -Hh / 2, d0}, {W / 2, Hh / 2, d0}, {-W / 2, Hh / 2, d0}};
  const auto ref_px = seen(K, corners, {0, 0, 0}, 0);
  cv::Mat grey_wall(480, 640, CV_8UC1, cv::Scalar(120));
  const cv::Mat reference = composite(grey_wall, poster, ref_px);
  Quad region;
  for (const auto& p : ref_px) region.emplace_back(p.x, p.y);
  auto view = [&](const std::string& seq, double step, const cv::Vec3d& C, double yaw, int blur) {
    const auto px = seen(K, corners, C, yaw);
    cv::Mat im = composite(clutter, poster, px);
    if (blur > 1) cv::filter2D(im, im, -1, cv::Mat::ones(1, blur, CV_32F) / blur);
    return View{seq, step, im, cv::Matx33d(cv::getPerspectiveTransform(ref_px, px))};
  };
  std::vector<Sequence> out;
  Sequence scale{"scale", "x", reference, region, K, true, {}};
  for (double s = 1.0; s <= 4.01; s += 0.5) scale.views.push_back(view("scale", s, {0, 0, d0 - s * d0}, 0, 0));
  out.push_back(scale);
  Sequence vp{"viewpoint", "deg", reference, region, K, true, {}};
  for (int deg = 0; deg <= 60; deg += 10) {
    const double a = deg * M_PI / 180, r = 1.5 * d0;  // round the poster's centre, 1.5x the goal's distance
    vp.views.push_back(view("viewpoint", deg, {-r * std::sin(a), 0, d0 - r * std::cos(a)}, a, 0));
  }
  out.push_back(vp);
  Sequence bl{"blur (scale 1.5)", "px", reference, region, K, true, {}};
  for (int b = 0; b <= 15; b += 3) bl.views.push_back(view("blur", b, {0, 0, -0.5 * d0}, 0, b));
  out.push_back(bl);
  return out;
}

struct Result {
  double ms = 0, us_per_kp = 0;
  int keypoints = 0, matches = 0, true_matches = 0;
  bool found = false;
};

Result evaluate(const FeatureType& f, const Sequence& s, const std::vector<cv::KeyPoint>& ref_kp, const cv::Mat& ref_desc,
                const View& v, const LandmarkDetector& pipeline) {
  Result r;
  std::vector<cv::KeyPoint> kp;
  cv::Mat desc;
  const auto t0 = std::chrono::steady_clock::now();
  f.compute(v.gray, cv::Mat(), kp, desc);
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  r.keypoints = static_cast<int>(kp.size());
  r.us_per_kp = kp.empty() ? 0 : 1e3 * r.ms / kp.size();
  if (kp.size() < 2 || ref_kp.size() < 2) return r;
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(f.norm).knnMatch(ref_desc, desc, knn, 2);
  std::vector<Vec2> m1, m2;
  for (const auto& k : knn) {
    if (k.size() < 2 || k[0].distance >= 0.8f * k[1].distance) continue;
    const Vec2 a(ref_kp[k[0].queryIdx].pt.x, ref_kp[k[0].queryIdx].pt.y), b(kp[k[0].trainIdx].pt.x, kp[k[0].trainIdx].pt.y);
    m1.push_back(a);
    m2.push_back(b);
    if ((apply(v.H, a) - b).norm() < 3.0) ++r.true_matches;
  }
  r.matches = static_cast<int>(m1.size());
  const Detection d = pipeline.fromMatches(m1, m2, s.K, v.gray.cols, v.gray.rows);
  if (d.found) {
    double e = 0;
    const Quad& q = pipeline.region();
    for (std::size_t i = 0; i < q.size(); ++i) e += (apply(v.H, q[i]) - d.corners[i]).norm() / q.size();
    r.found = e < 3.0;
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> names = featureNames();
  for (const char* n : {"surf", "brief", "freak"}) names.push_back(n);  // (said unavailable)
  std::string out_dir, poster = std::string(VS_NAV_SIM_WORLDS) + "/posters/starry_night_portrait.jpg";
  std::string list;
  cli::Command cmd("bench_features", "[--features a,b,...] [--poster IMAGE] [--out DIR]",
                   "The thesis's feature study (sec. 1.5.1-1.5.2) on views with true homographies. Features: all of sift orb\n"
                   "brisk akaze kaze mser_sift by default (surf, brief, freak: not in Debian's OpenCV, which lacks xfeatures2d).");
  cmd.add()("features", cli::po::value(&list), "comma-separated feature names")
      ("poster", cli::po::value(&poster)->default_value(poster), "the poster image of the synthetic sequences")
      ("out", cli::po::value(&out_dir), "a folder for features.csv");
  cmd.parse(argc, argv);
  if (!list.empty()) {
    names.clear();
    for (std::size_t p = 0, q; p <= list.size(); p = q + 1) {
      q = std::min(list.find(',', p), list.size());
      if (q > p) names.push_back(list.substr(p, q - p));
    }
  }
  std::vector<FeatureType> features;
  for (const auto& n : names) {
    try {
      features.push_back(featureType(n));
    } catch (const std::invalid_argument& e) {
      std::printf("(%s)\n", e.what());
    }
  }
  std::vector<Sequence> sequences;
  try {
    sequences.push_back(graf());
    for (auto& s : posterSequences(poster)) sequences.push_back(std::move(s));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_features: %s\n", e.what());
    return 2;
  }
  std::ofstream csv;
  if (!out_dir.empty()) csv.open(out_dir + "/features.csv");
  if (csv) csv << "sequence,step,feature,ms,us_per_keypoint,keypoints,matches,true_matches,found\n";
  for (const auto& s : sequences) {
    DetectorParams p;
    if (!s.planar) p.ransac.method = HomographyMethod::kFourPoint;
    const LandmarkDetector pipeline(s.reference, s.region, p);
    cv::Mat mask;
    if (!s.region.empty()) {
      mask = cv::Mat::zeros(s.reference.size(), CV_8UC1);
      std::vector<cv::Point> poly;
      for (const auto& c : s.region) poly.emplace_back(cvRound(c.x()), cvRound(c.y()));
      cv::fillConvexPoly(mask, poly, cv::Scalar(255));
    }
    std::printf("\n%s%s: true matches (share of the ratio-test matches); * = the pipeline (%s RANSAC) found the "
                "poster within 3 px\n| feature | ms/frame | us/keypoint |",
                s.name.c_str(), s.views.size() > 1 ? (" (steps in " + s.unit + ")").c_str() : "",
                s.planar ? "2-point" : "4-point");
    for (const auto& v : s.views) std::printf(" %g |", v.step);
    std::printf(" found |\n|---|---|---|");
    for (std::size_t k = 0; k < s.views.size(); ++k) std::printf("---|");
    std::printf("---|\n");
    for (const auto& f : features) {
      std::vector<cv::KeyPoint> ref_kp;
      cv::Mat ref_desc;
      f.compute(s.reference, mask, ref_kp, ref_desc);
      std::vector<Result> rs;
      for (const auto& v : s.views) rs.push_back(evaluate(f, s, ref_kp, ref_desc, v, pipeline));
      std::vector<double> ms, us;
      int found = 0;
      for (const auto& r : rs) {
        ms.push_back(r.ms);
        us.push_back(r.us_per_kp);
        found += r.found;
      }
      std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
      std::nth_element(us.begin(), us.begin() + us.size() / 2, us.end());
      std::printf("| %s | %.1f | %.1f |", f.name.c_str(), ms[ms.size() / 2], us[us.size() / 2]);
      for (const auto& r : rs)
        std::printf(" %d (%.0f%%)%s |", r.true_matches, r.matches ? 100.0 * r.true_matches / r.matches : 0.0,
                    r.found ? "*" : "");
      std::printf(" %d/%zu |\n", found, rs.size());
      for (std::size_t k = 0; k < rs.size() && csv; ++k)
        csv << s.name << "," << s.views[k].step << "," << f.name << "," << rs[k].ms << "," << rs[k].us_per_kp << ","
            << rs[k].keypoints << "," << rs[k].matches << "," << rs[k].true_matches << "," << rs[k].found << "\n";
      std::fflush(stdout);
    }
  }
  return 0;
}
