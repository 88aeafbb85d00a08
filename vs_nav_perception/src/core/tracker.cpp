#include "vs_nav_perception/tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace vs_nav_perception {

std::string validate(const TrackerParams& p) {
  std::ostringstream os;
  if (p.max_sample_points < 100) os << "max_sample_points must be >= 100; ";
  if (p.pyramid_levels < 1 || p.pyramid_levels > 5) os << "pyramid_levels must be in 1..5; ";
  if (!(p.huber >= 0)) os << "huber must be >= 0 (0 = off); ";
  if (p.finest_level < 0 || p.finest_level >= p.pyramid_levels) os << "finest_level must be in 0..pyramid_levels-1; ";
  if (p.max_iterations < 1) os << "max_iterations must be >= 1; ";
  if (!(p.damping >= 0)) os << "damping must be >= 0; ";
  if (!(p.max_residual > 0)) os << "max_residual must be > 0; ";
  if (!(p.max_scale_change > 1)) os << "max_scale_change must be > 1; ";
  if (!(p.min_area >= 0)) os << "min_area must be >= 0; ";
  if (!(p.margin >= 0)) os << "margin must be >= 0; ";
  if (!(p.refresh_scale > 1)) os << "refresh_scale must be > 1; ";
  if (!(p.crop_margin >= 0.1)) os << "crop_margin must be >= 0.1; ";
  return os.str();
}

namespace {
constexpr int kExtraTemplateLevels = 3;  // the template's pyramid reaches 8x smaller than it was taken
}  // namespace

PlanarTracker::PlanarTracker(const TrackerParams& params) : params_(params) {
  const std::string err = validate(params_);
  if (!err.empty()) throw std::invalid_argument("bad tracker parameters: " + err);
  esm_.levels = params_.pyramid_levels;
  esm_.finest_level = params_.finest_level;
  esm_.max_iterations = params_.max_iterations;
  esm_.damping = params_.damping;
  esm_.huber = params_.huber;
  esm_.photometric = params_.photometric;
  esm_.window_margin = params_.crop_margin;
}

PlanarTracker::~PlanarTracker() = default;

void PlanarTracker::setReference(const cv::Mat& reference) {
  reference_ = reference.empty() || reference.type() != CV_8UC1 ? cv::Mat() : reference.clone();
}

bool PlanarTracker::initialised() const { return initialised_; }

bool PlanarTracker::take(const cv::Mat& image, const Quad& region, std::string* reason) {
  return template_.build(image, region, params_.max_sample_points,
                         std::min(6, params_.pyramid_levels + kExtraTemplateLevels), reason);
}

bool PlanarTracker::init(const cv::Mat& image, const Quad& reference_region, const Mat3& G, std::string* reason) {
  initialised_ = false;
  anchored_ = false;
  auto fail = [&](const std::string& why) {
    if (reason) *reason = why;
    return false;
  };
  if (image.empty() || image.type() != CV_8UC1) return fail("the image is not 8-bit grey");
  const Quad q = transfer(G, reference_region);
  if (!isConvexQuad(q)) return fail("the poster's region is not a convex quadrilateral");
  const double area = quadArea(q);
  if (area < params_.min_area) return fail("the poster's image is too small to track");
  // the template must lie in the image (ESM cannot sample outside it)
  for (const auto& c : q)
    if (c.x() < 1 || c.y() < 1 || c.x() > image.cols - 2 || c.y() > image.rows - 2)
      return fail("the poster is not wholly in view");
  width_ = image.cols;
  height_ = image.rows;
  reference_region_ = reference_region;
  G_ = G;
  last_area_ = area;
  if (anchor(area)) return initialised_ = true;
  G_init_ = G;
  H_ = Mat3::Identity();
  template_area_ = area;
  std::string why;
  if (!take(image, q, &why)) return fail("the template cannot be taken: " + why);
  return initialised_ = true;
}

bool PlanarTracker::anchor(double area) {
  const double ref_area = reference_.empty() ? 0.0 : quadArea(reference_region_);
  const double s2 = params_.refresh_scale * params_.refresh_scale;
  if (!(ref_area > 0) || area > ref_area * s2) return false;
  if (!take(reference_, reference_region_, nullptr)) return false;
  G_init_ = Mat3::Identity();
  H_ = G_;
  template_area_ = ref_area;
  anchored_ = true;
  return true;
}

TrackResult PlanarTracker::track(const cv::Mat& image) {
  TrackResult r;
  const auto t0 = std::chrono::steady_clock::now();
  if (!initialised_) {
    r.reason = "not initialised";
    return r;
  }
  if (image.type() != CV_8UC1 || image.cols != width_ || image.rows != height_) {
    r.reason = "the image changed size or type";
    initialised_ = false;
    return r;
  }
  const EsmResult e = template_.align(image, H_, esm_);
  r.iterations = e.iterations;
  r.residual = e.residual;
  auto lost = [&](const std::string& why) {
    r.ok = false;
    r.reason = why;
    initialised_ = false;
    r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  if (!e.ok) return lost("ESM failed: " + e.reason);
  r.G = e.H * G_init_;
  r.G /= r.G(2, 2);
  r.corners = transfer(r.G, reference_region_);
  // quality checks
  if (!r.G.allFinite()) return lost("ESM diverged");
  if (!isConvexQuad(r.corners)) return lost("the tracked corners are no longer convex");
  const double area = quadArea(r.corners);
  if (area < params_.min_area) return lost("the poster became too small");
  if (area > last_area_ * params_.max_scale_change || area * params_.max_scale_change < last_area_)
    return lost("the poster's size jumped between frames");
  const double size = std::sqrt(area), m = params_.margin * size;
  for (const auto& c : r.corners)
    if (c.x() < -m || c.y() < -m || c.x() > width_ - 1 + m || c.y() > height_ - 1 + m)
      return lost("the poster is leaving the image");
  if (r.residual > params_.max_residual) return lost("the intensity residual is too large");
  last_area_ = area;
  G_ = r.G;
  H_ = e.H;
  r.ok = true;
  // the template: the reference wherever the poster is not much larger than in it; else a
  // frame, re-taken when the poster grew past refresh_scale (a template taken far away
  // lacks the detail the near poster shows; a smaller poster uses the template's pyramid)
  const double s2 = params_.refresh_scale * params_.refresh_scale;
  const bool grown = area > template_area_ * s2;
  if ((grown || !anchored_) && anchor(area)) {
    if (!anchored_) ++refreshes_;
  } else if (grown) {
    anchored_ = false;
    const Quad q = r.corners;
    bool inside = true;
    for (const auto& c : q) inside = inside && c.x() >= 1 && c.y() >= 1 && c.x() <= width_ - 2 && c.y() <= height_ - 2;
    if (inside && take(image, q, nullptr)) {
      G_init_ = r.G;
      H_ = Mat3::Identity();
      template_area_ = area;
      ++refreshes_;
    }
  }
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace vs_nav_perception
