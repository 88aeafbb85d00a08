#include "vs_nav_perception/appearance.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace vs_nav_perception {

AppearanceScore appearanceScore(const cv::Mat& reference, const Quad& region, const Mat3& G, const cv::Mat& image,
                                double blur) {
  AppearanceScore a;
  if (reference.empty() || image.empty() || reference.type() != CV_8UC1 || image.type() != CV_8UC1) {
    a.reason = "the images must be 8-bit grey";
    return a;
  }
  if (region.size() != 4 || !G.allFinite()) {
    a.reason = "no region or no homography";
    return a;
  }
  const Quad cur = transfer(G, region);
  const double area_ref = quadArea(region), area_cur = quadArea(cur);
  if (!(area_ref > 16) || !(area_cur > 16)) {
    a.reason = "the poster is too small to compare";
    return a;
  }
  // compared at the poster's resolution in the current image (never finer than the reference's)
  const double s = std::min(1.0, std::sqrt(area_cur / area_ref));
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const auto& c : region) {
    x0 = std::min(x0, c.x()), y0 = std::min(y0, c.y()), x1 = std::max(x1, c.x()), y1 = std::max(y1, c.y());
  }
  const cv::Size size(std::max(8, int(std::ceil((x1 - x0) * s)) + 1), std::max(8, int(std::ceil((y1 - y0) * s)) + 1));
  // canvas px -> reference px, and -> current px through G
  const cv::Matx33d C(1 / s, 0, x0, 0, 1 / s, y0, 0, 0, 1);
  cv::Matx33d Gm;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Gm(i, j) = G(i, j);
  const cv::Mat to_cur(Gm * C), to_ref(C);
  cv::Mat ref_c, cur_c, inside;
  // the reference, low-passed to the canvas's resolution first
  cv::Mat ref_src = reference;
  if (s < 0.99) cv::GaussianBlur(reference, ref_src, cv::Size(0, 0), 0.5 / s);
  cv::warpPerspective(ref_src, ref_c, to_ref, size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  cv::warpPerspective(image, cur_c, to_cur, size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  cv::warpPerspective(cv::Mat(image.size(), CV_8U, cv::Scalar(255)), inside, to_cur, size,
                      cv::INTER_NEAREST | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, cv::Scalar(0));
  // the region on the canvas, its border left out (a pixel of error there is the background)
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  std::vector<cv::Point> poly;
  for (const auto& c : region) poly.emplace_back(int(std::lround((c.x() - x0) * s)), int(std::lround((c.y() - y0) * s)));
  cv::fillConvexPoly(mask, poly, cv::Scalar(255));
  cv::erode(mask, mask, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5)));
  const int region_px = cv::countNonZero(mask);
  cv::bitwise_and(mask, inside, mask);
  a.pixels = cv::countNonZero(mask);
  a.visible = region_px > 0 ? double(a.pixels) / region_px : 0.0;
  if (a.pixels < 64) {
    a.reason = "too little of the poster inside the image to compare";
    return a;
  }
  cv::Mat r, c;
  ref_c.convertTo(r, CV_32F);
  cur_c.convertTo(c, CV_32F);
  if (blur > 0) {
    cv::GaussianBlur(r, r, cv::Size(0, 0), blur);
    cv::GaussianBlur(c, c, cv::Size(0, 0), blur);
  }
  const cv::Scalar mr = cv::mean(r, mask), mc = cv::mean(c, mask);
  r -= mr[0];
  c -= mc[0];
  cv::Mat fm;
  mask.convertTo(fm, CV_32F, 1.0 / 255);
  const double rc = cv::sum(r.mul(c).mul(fm))[0], rr = cv::sum(r.mul(r).mul(fm))[0], cc = cv::sum(c.mul(c).mul(fm))[0];
  if (!(rr > 1e-6 * a.pixels) || !(cc > 1e-6 * a.pixels)) {
    a.ncc = 0.0;  // a flat patch on either side: nothing confirms
    return a;
  }
  a.ncc = rc / std::sqrt(rr * cc);
  return a;
}

}  // namespace vs_nav_perception
