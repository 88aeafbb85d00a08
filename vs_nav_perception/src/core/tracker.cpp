#include "vs_nav_perception/tracker.h"

#include <chrono>
#include <mutex>
#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <gsl/gsl_errno.h>
#include <visp3/core/vpImageConvert.h>
#include <visp3/tt/vpTemplateTrackerSSDESM.h>
#include <visp3/tt/vpTemplateTrackerWarpHomographySL3.h>

namespace vs_nav_perception {

std::string validate(const TrackerParams& p) {
  std::ostringstream os;
  if (p.max_sample_points < 100) os << "max_sample_points must be >= 100; ";
  if (p.pyramid_levels < 1 || p.pyramid_levels > 5) os << "pyramid_levels must be in 1..5; ";
  if (p.finest_level < 0 || p.finest_level >= p.pyramid_levels) os << "finest_level must be in 0..pyramid_levels-1; ";
  if (p.max_iterations < 1) os << "max_iterations must be >= 1; ";
  if (!(p.lambda > 0)) os << "lambda must be > 0; ";
  if (!(p.max_residual > 0)) os << "max_residual must be > 0; ";
  if (!(p.max_scale_change > 1)) os << "max_scale_change must be > 1; ";
  if (!(p.min_area >= 0)) os << "min_area must be >= 0; ";
  if (!(p.margin >= 0)) os << "margin must be >= 0; ";
  if (!(p.refresh_scale > 1)) os << "refresh_scale must be > 1; ";
  if (!(p.crop_margin >= 0.1)) os << "crop_margin must be >= 0.1; ";
  return os.str();
}

struct PlanarTracker::Impl {
  vpTemplateTrackerWarpHomographySL3 warp;
  std::unique_ptr<vpTemplateTrackerSSDESM> tracker;
  vpImage<unsigned char> frame;
  double ssd0 = 0.0;  // the template against its own frame: ViSP compares a blurred template
};

PlanarTracker::PlanarTracker(const TrackerParams& params) : impl_(std::make_unique<Impl>()), params_(params) {
  // ViSP 3.5 inverts ESM's normal matrices with GSL, whose default error handler aborts the
  // process on a singular matrix (a degenerate template): the whole nodelet manager died of
  // it once. Off, GSL returns codes and the non-finite result is caught below as divergence.
  static std::once_flag gsl_quiet;
  std::call_once(gsl_quiet, [] { gsl_set_error_handler_off(); });
  const std::string err = validate(params_);
  if (!err.empty()) throw std::invalid_argument("bad tracker parameters: " + err);
}

PlanarTracker::~PlanarTracker() = default;

void PlanarTracker::setReference(const cv::Mat& reference) {
  reference_ = reference.empty() || reference.type() != CV_8UC1 ? cv::Mat() : reference.clone();
}

bool PlanarTracker::initialised() const { return impl_->tracker != nullptr; }

bool PlanarTracker::init(const cv::Mat& image, const Quad& reference_region, const Mat3& G, std::string* reason) {
  impl_->tracker.reset();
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
  G_init_ = G;
  G_ = G;
  last_area_ = area;
  template_area_ = area;
  // the window ESM works in: the poster's bounding box grown by crop_margin of its size
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const auto& c : q) x0 = std::min(x0, c.x()), y0 = std::min(y0, c.y()), x1 = std::max(x1, c.x()), y1 = std::max(y1, c.y());
  const double mx = params_.crop_margin * (x1 - x0), my = params_.crop_margin * (y1 - y0);
  crop_x_ = std::max(0, static_cast<int>(std::floor(x0 - mx)));
  crop_y_ = std::max(0, static_cast<int>(std::floor(y0 - my)));
  crop_w_ = std::min(image.cols, static_cast<int>(std::ceil(x1 + mx)) + 1) - crop_x_;
  crop_h_ = std::min(image.rows, static_cast<int>(std::ceil(y1 + my)) + 1) - crop_y_;
  vpImageConvert::convert(image(cv::Rect(crop_x_, crop_y_, crop_w_, crop_h_)).clone(), impl_->frame);
  impl_->tracker = std::make_unique<vpTemplateTrackerSSDESM>(&impl_->warp);
  auto& t = *impl_->tracker;
  const int step = std::max(1, static_cast<int>(std::ceil(std::sqrt(area / params_.max_sample_points))));
  t.setSampling(step, step);
  t.setLambda(params_.lambda);
  t.setIterationMax(static_cast<unsigned int>(params_.max_iterations));
  t.setPyramidal(static_cast<unsigned int>(params_.pyramid_levels), static_cast<unsigned int>(params_.finest_level));
  // two triangles covering the quadrilateral; ViSP image points are (row, column)
  std::vector<vpImagePoint> ip;
  for (int k : {0, 1, 2, 0, 2, 3}) ip.emplace_back(q[k].y() - crop_y_, q[k].x() - crop_x_);
  try {
    t.initFromPoints(impl_->frame, ip, false);
    impl_->ssd0 = t.getSSD(impl_->frame, vpColVector(impl_->warp.getNbParam(), 0.0));
  } catch (const vpException& e) {
    impl_->tracker.reset();
    return fail(std::string("ViSP refused the template: ") + e.getMessage());
  }
  return true;
}

TrackResult PlanarTracker::track(const cv::Mat& image) {
  TrackResult r;
  const auto t0 = std::chrono::steady_clock::now();
  if (!impl_->tracker) {
    r.reason = "not initialised";
    return r;
  }
  if (image.type() != CV_8UC1 || image.cols != width_ || image.rows != height_) {
    r.reason = "the image changed size or type";
    impl_->tracker.reset();
    return r;
  }
  vpImageConvert::convert(image(cv::Rect(crop_x_, crop_y_, crop_w_, crop_h_)).clone(), impl_->frame);
  auto& t = *impl_->tracker;
  try {
    t.track(impl_->frame);
  } catch (const vpException& e) {
    r.reason = std::string("ESM failed: ") + e.getMessage();
    impl_->tracker.reset();
    return r;
  }
  // template image -> current image. ViSP's homography maps (u, v) = (column, row),
  // although its image points are (row, column) (test_tracker checks the direction).
  const vpColVector p = t.getp();
  impl_->warp.computeCoeff(p);
  const vpHomography H = impl_->warp.getHomography();
  Mat3 W;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) W(i, j) = H[i][j];
  // W works in window coordinates: x_image = o + W (x_template_image - o)
  Mat3 To = Mat3::Identity(), Tmo = Mat3::Identity();
  To(0, 2) = crop_x_, To(1, 2) = crop_y_;
  Tmo(0, 2) = -crop_x_, Tmo(1, 2) = -crop_y_;
  r.G = To * W * Tmo * G_init_;
  r.G /= r.G(2, 2);
  r.corners = transfer(r.G, reference_region_);
  r.iterations = static_cast<int>(t.getNbIteration());
  // getSSD: the mean squared intensity difference over the template's points; the part
  // above what the template gives against its own frame is the tracking residual
  const double ssd = t.getSSD(impl_->frame, p);
  r.residual = std::sqrt(std::max(0.0, ssd - impl_->ssd0));
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // quality checks
  auto lost = [&](const std::string& why) {
    r.ok = false;
    r.reason = why;
    impl_->tracker.reset();
    return r;
  };
  if (!r.G.allFinite() || t.getDiverge()) return lost("ESM diverged");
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
  r.ok = true;
  // a template taken far away loses detail as the poster grows (and the other way round),
  // and the window must keep the poster with a margin: re-take both from this frame
  const double s2 = params_.refresh_scale * params_.refresh_scale;
  bool near_edge = false;
  const double edge = 0.15 * size;
  for (const auto& c : r.corners)
    near_edge = near_edge || (c.x() - crop_x_ < edge && crop_x_ > 0) || (c.y() - crop_y_ < edge && crop_y_ > 0) ||
                (crop_x_ + crop_w_ - 1 - c.x() < edge && crop_x_ + crop_w_ < width_) ||
                (crop_y_ + crop_h_ - 1 - c.y() < edge && crop_y_ + crop_h_ < height_);
  // near the reference's scale the template is the reference warped onto this frame
  const double ref_area = reference_.empty() ? 0.0 : quadArea(reference_region_);
  const bool reference_scale = ref_area > 0 && area < ref_area * s2 && area * s2 > ref_area;
  if (area > template_area_ * s2 || area * s2 < template_area_ || near_edge || (reference_scale && !anchored_)) {
    const Mat3 G = r.G;
    const Quad region = reference_region_;
    const int refreshes = refreshes_ + 1;
    bool ok = false;
    if (reference_scale) {
      // the reference seen through G, over this frame where it does not reach
      cv::Mat templ = image.clone();
      cv::Mat Gcv;
      cv::eigen2cv(G, Gcv);
      cv::warpPerspective(reference_, templ, Gcv, image.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
      ok = init(templ, region, G);
      anchored_ = ok;
    }
    if (!ok) ok = init(image, region, G);
    if (ok) refreshes_ = refreshes;
    else impl_->tracker.reset();  // cannot happen for a frame that just passed the checks above
  }
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace vs_nav_perception
