#include "vs_nav_perception/camera.h"

#include <cmath>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "vs_nav_common/reference_format.h"

namespace vs_nav_perception {

Vec2 transfer(const Mat3& G, const Vec2& m, double* w) {
  const Vec3 p = G * Vec3(m.x(), m.y(), 1.0);
  if (w) *w = p.z();
  return Vec2(p.x() / p.z(), p.y() / p.z());
}

Quad transfer(const Mat3& G, const Quad& q) {
  Quad out;
  for (const auto& m : q) out.push_back(transfer(G, m));
  return out;
}

bool isConvexQuad(const Quad& q) {
  if (q.size() != 4) return false;
  double u[4], v[4];
  for (int i = 0; i < 4; ++i) u[i] = q[i].x(), v[i] = q[i].y();
  return vs_nav_common::isConvexQuad(u, v);
}

double quadArea(const Quad& q) {
  double a = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const Vec2& p = q[i];
    const Vec2& r = q[(i + 1) % q.size()];
    a += p.x() * r.y() - r.x() * p.y();
  }
  return std::abs(a) / 2;
}

Quad quadOf(const std::vector<double>& corners) {
  Quad q;
  for (std::size_t k = 0; k + 1 < corners.size() && q.size() < 4; k += 2) q.emplace_back(corners[k], corners[k + 1]);
  return q.size() == 4 ? q : Quad{};
}

Quad largestQuad(const std::vector<double>& corners) {
  Quad best;
  double area = 0;
  for (std::size_t k = 0; k + 8 <= corners.size(); k += 8) {
    const Quad q = quadOf(std::vector<double>(corners.begin() + static_cast<long>(k), corners.begin() + static_cast<long>(k) + 8));
    if (quadArea(q) > area) area = quadArea(q), best = q;
  }
  return best;
}

Mat3 homographyFromCorners(const Quad& from, const Quad& to) {
  std::vector<cv::Point2f> a, b;
  for (std::size_t k = 0; k < 4 && k < from.size() && k < to.size(); ++k) {
    a.emplace_back(float(from[k].x()), float(from[k].y()));
    b.emplace_back(float(to[k].x()), float(to[k].y()));
  }
  const cv::Mat H = cv::getPerspectiveTransform(a, b);
  Mat3 G;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) G(i, j) = H.at<double>(i, j);
  return G;
}

}  // namespace vs_nav_perception
