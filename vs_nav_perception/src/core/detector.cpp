#include "vs_nav_perception/detector.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "vs_nav_perception/appearance.h"

namespace vs_nav_perception {
namespace {

using Clock = std::chrono::steady_clock;
double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }
constexpr double kRefineNccTolerance = 0.05;
constexpr int kCoarseMinSide = 160;  // px: smaller images are searched at full resolution only

}  // namespace

cv::Mat toGray(const cv::Mat& image) {
  if (image.empty() || image.depth() != CV_8U) return cv::Mat();
  cv::Mat g;
  if (image.channels() == 1) g = image.clone();
  else if (image.channels() == 3) cv::cvtColor(image, g, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4) cv::cvtColor(image, g, cv::COLOR_BGRA2GRAY);
  return g;
}

std::string validate(const DetectorParams& p) {
  std::ostringstream os;
  const auto names = featureNames();
  if (std::find(names.begin(), names.end(), p.feature) == names.end()) {
    os << "feature must be one of";
    for (const auto& n : names) os << " " << n;
    os << " (got '" << p.feature << "'); ";
  }
  if (p.max_features < 10) os << "max_features must be >= 10; ";
  if (p.keypoint_grid < 0 || p.keypoint_grid > 16) os << "keypoint_grid must be in [0, 16] cells a side; ";
  if (!(p.ratio > 0 && p.ratio <= 1)) os << "ratio must be in (0, 1]; ";
  if (p.ransac.max_iterations < 1) os << "ransac/max_iterations must be >= 1; ";
  if (!(p.ransac.confidence > 0 && p.ransac.confidence < 1)) os << "ransac/confidence must be in (0, 1); ";
  if (!(p.ransac.threshold > 0)) os << "ransac/threshold must be > 0 px; ";
  if (p.min_inliers < 4) os << "min_inliers must be >= 4; ";
  if (p.verified_min_inliers < 4 || p.verified_min_inliers > p.min_inliers)
    os << "verify/min_inliers must be in [4, min_inliers]; ";
  if (!(p.min_ncc > -1 && p.min_ncc <= 1)) os << "verify/min_ncc must be in (-1, 1]; ";
  if (p.coarse_first && !p.refine)
    os << "coarse_first needs refine/enabled (the half-resolution corners are refined at full resolution); ";
  if (!(p.refine_max_shift > 0)) os << "refine/max_shift must be > 0 (of the poster's size); ";
  if (!(p.min_area >= 0)) os << "min_area must be >= 0 px^2; ";
  if (!(p.max_extent > 0)) os << "max_extent must be > 0; ";
  return os.str();
}

LandmarkDetector::LandmarkDetector(const cv::Mat& reference, const Quad& region, const DetectorParams& params)
    : params_(params), region_(region) {
  const std::string err = validate(params_);
  if (!err.empty()) throw std::invalid_argument("bad detector parameters: " + err);
  const cv::Mat gray = toGray(reference);
  if (gray.empty()) throw std::invalid_argument("the reference image is empty or not 8-bit");
  const double w = gray.cols - 1, h = gray.rows - 1;
  if (region_.empty()) region_ = {Vec2(0, 0), Vec2(w, 0), Vec2(w, h), Vec2(0, h)};
  if (!isConvexQuad(region_)) throw std::invalid_argument("the reference region is not a convex quadrilateral");
  for (const auto& c : region_)
    if (c.x() < -0.5 || c.y() < -0.5 || c.x() > w + 0.5 || c.y() > h + 0.5)
      throw std::invalid_argument("the reference region leaves the reference image");
  cv::Mat mask = cv::Mat::zeros(gray.size(), CV_8U);
  std::vector<cv::Point> poly;
  for (const auto& c : region_) poly.emplace_back(int(std::lround(c.x())), int(std::lround(c.y())));
  cv::fillConvexPoly(mask, poly, cv::Scalar(255));
  feature_ = featureType(params_.feature, params_.max_features, params_.keypoint_grid);  // (throws: surf without nonfree)
  feature_.compute(gray, mask, ref_keypoints_, ref_descriptors_);
  std::string upper = params_.feature;
  for (auto& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  ref_gray_ = gray;
  // (a region without texture has no keypoints either: refused below; refinement then off)
  if (params_.refine) esm_template_.build(gray, region_, 3000, 6);
  if (static_cast<int>(ref_keypoints_.size()) < params_.min_inliers)
    throw std::invalid_argument("the reference region has only " + std::to_string(ref_keypoints_.size()) + " " +
                                upper + " features (min_inliers = " + std::to_string(params_.min_inliers) + ")");
  // exhaustive matching (L2 or Hamming, the descriptor's): deterministic (FLANN's randomised
  // trees made results depend on the process's rand() state) and, at ~1500 x 1500
  // descriptors, a few ms on one core
  matcher_ = cv::makePtr<cv::BFMatcher>(feature_.norm, false);
  matcher_->add(std::vector<cv::Mat>{ref_descriptors_});
  matcher_->train();
}

int LandmarkDetector::match(const cv::Mat& gray, std::vector<Vec2>& a, std::vector<Vec2>& b) const {
  return match(gray, a, b, nullptr);
}

int LandmarkDetector::match(const cv::Mat& gray, std::vector<Vec2>& a, std::vector<Vec2>& b,
                            std::chrono::steady_clock::time_point* features_done) const {
  a.clear();
  b.clear();
  std::vector<cv::KeyPoint> kp;
  cv::Mat desc;
  feature_.compute(gray, cv::Mat(), kp, desc);
  if (features_done) *features_done = Clock::now();
  if (kp.size() < 2) return static_cast<int>(kp.size());
  std::vector<std::vector<cv::DMatch>> knn;
  matcher_->knnMatch(desc, knn, 2);
  for (const auto& m : knn)
    if (m.size() == 2 && m[0].distance < params_.ratio * m[1].distance) {
      const auto& r = ref_keypoints_[m[0].trainIdx].pt;
      const auto& c = kp[m[0].queryIdx].pt;
      a.emplace_back(r.x, r.y);
      b.emplace_back(c.x, c.y);
    }
  return static_cast<int>(kp.size());
}

Detection LandmarkDetector::fromMatches(const std::vector<Vec2>& ref_pts, const std::vector<Vec2>& cur_pts,
                                        const Intrinsics& K, int width, int height) const {
  Detection d;
  d.matches = static_cast<int>(ref_pts.size());
  const auto t0 = Clock::now();
  const int least = params_.verified_min_inliers;  // <= min_inliers (validate)
  if (d.matches < least) {
    d.reason = "only " + std::to_string(d.matches) + " matches";
    return d;
  }
  const HomographyResult r = estimateHomography(ref_pts, cur_pts, K, params_.ransac);
  d.ms_ransac = ms(t0, Clock::now());
  d.hypotheses = r.hypotheses;
  d.inliers = r.inliers;
  d.G = r.G;
  d.H_N = r.H_N;
  const std::string few = "only " + std::to_string(r.inliers) + " inliers of " + std::to_string(d.matches) + " matches";
  if (!r.found || r.inliers < least) {
    d.reason = few;
    return d;
  }
  // geometric sanity: in front of the camera, convex, plausible size and place
  d.corners.clear();
  for (const auto& c : region_) {
    double w;
    d.corners.push_back(transfer(r.G, c, &w));
    if (!(w > 0)) {
      d.reason = "a corner of the poster would be behind the camera";
      return d;
    }
  }
  if (!isConvexQuad(d.corners)) {
    d.reason = "the poster's corners do not form a convex quadrilateral";
    return d;
  }
  const double area = quadArea(d.corners);
  if (area < params_.min_area) {
    d.reason = "the poster's image is too small (" + std::to_string(int(area)) + " px^2)";
    return d;
  }
  const double ex = params_.max_extent;
  for (const auto& c : d.corners)
    if (c.x() < -ex * width || c.x() > (1 + ex) * width || c.y() < -ex * height || c.y() > (1 + ex) * height) {
      d.reason = "a corner of the poster lies implausibly far outside the image";
      return d;
    }
  d.candidate = true;
  d.found = r.inliers >= params_.min_inliers;
  if (!d.found) d.reason = few + " and the appearance not checked";
  return d;
}

void LandmarkDetector::refine(const cv::Mat& gray, const Intrinsics& K, Detection& d) const {
  const EsmResult e = esm_template_.align(gray, d.G, EsmParams{});
  if (!e.ok) return;
  const Quad q = transfer(e.H, region_);
  double shift = 0;
  for (int k = 0; k < 4; ++k) shift = std::max(shift, (q[k] - d.corners[k]).norm());
  d.refine_shift = shift;
  if (!(shift <= params_.refine_max_shift * std::sqrt(quadArea(d.corners))) || !isConvexQuad(q)) return;
  // ESM must not have wandered off: the poster must look as much like itself there (the
  // score's 1-px smoothing makes a sub-pixel correction change it by ~0.01 either way)
  const AppearanceScore look = appearanceScore(ref_gray_, region_, e.H, gray);
  if (!look.reason.empty() || look.ncc < d.ncc - kRefineNccTolerance) return;
  d.G = e.H / e.H(2, 2);
  d.H_N = K.Kinv() * d.G * K.K();
  d.corners = q;
  d.ncc = look.ncc;
  d.refined = true;
}

Detection LandmarkDetector::detect(const cv::Mat& image, const Intrinsics& K) const {
  const auto t0 = Clock::now();
  Detection d;
  const std::string kerr = validate(K);
  if (!kerr.empty()) {
    d.reason = "bad camera intrinsics: " + kerr;
    return d;
  }
  const cv::Mat gray = toGray(image);
  if (gray.empty()) {
    d.reason = "the image is empty or not 8-bit";
    return d;
  }
  if (params_.coarse_first && gray.cols >= 2 * kCoarseMinSide && gray.rows >= 2 * kCoarseMinSide) {
    // a near poster is found on a quarter of the pixels (the features cost a quarter); ESM
    // then puts its corners at full resolution
    cv::Mat half;
    cv::pyrDown(gray, half);
    d = detectOn(gray, half, 2.0, K, t0);
    d.at_half_resolution = true;
    if (d.found && d.refined) return d;  // (not refined: the full-resolution search decides)
  }
  const std::string coarse_reason = d.at_half_resolution && !d.found ? d.reason : "";
  d = detectOn(gray, gray, 1.0, K, t0);
  if (!d.found && !coarse_reason.empty() && coarse_reason != d.reason) d.reason += " (at half resolution: " + coarse_reason + ")";
  return d;
}

Detection LandmarkDetector::detectOn(const cv::Mat& gray, const cv::Mat& features_image, double scale,
                                     const Intrinsics& K, Clock::time_point t0) const {
  std::vector<Vec2> a, b;
  Clock::time_point t1;
  const auto f0 = Clock::now();
  const int keypoints = match(features_image, a, b, &t1);
  for (auto& p : b) p *= scale;  // pyrDown: pixel i of the half image is centred on pixel 2i
  const auto t2 = Clock::now();
  Detection d = fromMatches(a, b, K, gray.cols, gray.rows);
  if (d.candidate) {
    // the appearance where G puts the poster: what lets a detection stand on few inliers
    const AppearanceScore look = appearanceScore(ref_gray_, region_, d.G, gray);
    d.ncc = look.ncc;
    if (!d.found) {
      d.verified = d.found = look.reason.empty() && look.ncc >= params_.min_ncc;
      if (!d.found) {
        std::ostringstream os;
        os.setf(std::ios::fixed);
        os.precision(3);
        os << "only " << d.inliers << " inliers of " << d.matches << " matches and the appearance does not confirm ("
           << (look.reason.empty() ? "NCC " : look.reason);
        if (look.reason.empty()) os << look.ncc << " < " << params_.min_ncc;
        os << ")";
        d.reason = os.str();
      } else {
        d.reason.clear();
      }
    }
  }
  if (d.found && params_.refine && !esm_template_.empty()) {
    const auto r0 = Clock::now();
    refine(gray, K, d);
    d.ms_refine = ms(r0, Clock::now());
    if (d.verified && !d.refined) {
      // few inliers, and ESM cannot settle near their G: a smooth poster can correlate well
      // with a G a quarter of its size off, ESM's pull away from it says so
      std::ostringstream os;
      os.setf(std::ios::fixed);
      os.precision(1);
      os << "only " << d.inliers << " inliers of " << d.matches << " matches and ESM's refinement refused (a corner moved "
         << d.refine_shift << " px)";
      d.found = d.verified = false;
      d.reason = os.str();
    }
  }
  d.keypoints = keypoints;
  d.ms_features = ms(f0, t1);
  d.ms_matching = ms(t1, t2);
  d.ms_total = ms(t0, Clock::now());
  return d;
}

}  // namespace vs_nav_perception
