#include "vs_nav_sim/geometry.h"
#include "vs_nav_sim/visibility.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace vs_nav_sim {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

/// Unlit rendering with the shading baked into the colours: a fixed light from above and
/// slightly to one side, so that the faces of a box read as different tones.
Color shade(const Color& c, const Vector3d& normal) {
  static const Vector3d light = Vector3d(0.45, 0.3, 0.85).normalized();
  const double k = 0.6 + 0.4 * std::max(0.0, normal.dot(light));
  return {c.r * k, c.g * k, c.b * k};
}

class Builder {
 public:
  explicit Builder(SceneGeometry& g) : g_(g) {}

  int owner(const std::string& name) {
    g_.owners.push_back(name);
    return static_cast<int>(g_.owners.size()) - 1;
  }

  int texture(cv::Mat im) {
    g_.textures.push_back(std::move(im));
    return static_cast<int>(g_.textures.size()) - 1;
  }

  /// Quad a-b-c-d, counter-clockwise seen from outside; uv per corner.
  void quad(const std::array<Vector3d, 4>& p, const std::array<Vector2d, 4>& uv, const Color& color, int tex,
            bool solid, int own) {
    const Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]).normalized();
    Triangle t;
    t.color = tex >= 0 ? color : shade(color, n);
    t.texture = tex;
    t.solid = solid;
    t.owner = own;
    t.v = {p[0], p[1], p[2]};
    t.uv = {uv[0], uv[1], uv[2]};
    g_.triangles.push_back(t);
    t.v = {p[0], p[2], p[3]};
    t.uv = {uv[0], uv[2], uv[3]};
    g_.triangles.push_back(t);
  }

  void tri(const Vector3d& a, const Vector3d& b, const Vector3d& c, const Color& color, bool solid, int own) {
    Triangle t;
    const Vector3d n = (b - a).cross(c - a).normalized();
    t.v = {a, b, c};
    t.uv = {Vector2d::Zero(), Vector2d::Zero(), Vector2d::Zero()};
    t.color = shade(color, n);
    t.solid = solid;
    t.owner = own;
    g_.triangles.push_back(t);
  }

  /// Vertical prism over a convex polygon `base` (counter-clockwise, map frame), from z0 to z1.
  void prism(const std::vector<Vector2d>& base, double z0, double z1, const Surface& s, int tex, int own) {
    const std::size_t n = base.size();
    double along = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vector2d& a = base[i];
      const Vector2d& b = base[(i + 1) % n];
      const double len = (b - a).norm();
      const double u0 = along / s.texture_size, u1 = (along + len) / s.texture_size;
      const double v0 = 0.0, v1 = (z1 - z0) / s.texture_size;
      // outside is to the right of a->b for a counter-clockwise polygon; corners ccw seen
      // from outside: a-bottom, b-bottom, b-top, a-top.
      quad({Vector3d(a.x(), a.y(), z0), Vector3d(b.x(), b.y(), z0), Vector3d(b.x(), b.y(), z1),
            Vector3d(a.x(), a.y(), z1)},
           {Vector2d(u0, v1), Vector2d(u1, v1), Vector2d(u1, v0), Vector2d(u0, v0)}, s.color, tex, true, own);
      along += len;
    }
    // top (fan, ccw seen from above) and bottom
    for (std::size_t i = 1; i + 1 < n; ++i) {
      tri(Vector3d(base[0].x(), base[0].y(), z1), Vector3d(base[i].x(), base[i].y(), z1),
          Vector3d(base[i + 1].x(), base[i + 1].y(), z1), s.color, true, own);
      tri(Vector3d(base[0].x(), base[0].y(), z0), Vector3d(base[i + 1].x(), base[i + 1].y(), z0),
          Vector3d(base[i].x(), base[i].y(), z0), s.color, true, own);
    }
  }

 private:
  SceneGeometry& g_;
};

std::vector<Vector2d> rectangle(const Vector2d& c, double sx, double sy, double yaw) {
  const Eigen::Rotation2Dd R(yaw);
  std::vector<Vector2d> p;
  for (const auto& d : {Vector2d(-sx / 2, -sy / 2), Vector2d(sx / 2, -sy / 2), Vector2d(sx / 2, sy / 2),
                        Vector2d(-sx / 2, sy / 2)})
    p.push_back(c + R * d);
  return p;
}

}  // namespace

int cylinderFacets(double radius, double tolerance) {
  const double ratio = std::clamp(1.0 - tolerance / radius, -1.0, 1.0);
  const int n = static_cast<int>(std::ceil(M_PI / std::acos(ratio)));
  return std::clamp(n, 12, 720);
}

cv::Mat noiseTexture(std::uint64_t seed, int size, const Color& base, double contrast) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  cv::Mat acc(size, size, CV_64F, cv::Scalar(0));
  double amp = 1.0, norm = 0.0;
  for (int cells = 4; cells <= size / 2; cells *= 2) {
    // periodic lattice of random values, bicubic-interpolated (smoothstep) -> tileable
    std::vector<double> lattice(static_cast<std::size_t>(cells * cells));
    for (auto& v : lattice) v = U(rng);
    for (int y = 0; y < size; ++y) {
      const double fy = static_cast<double>(y) * cells / size;
      const int y0 = static_cast<int>(fy) % cells, y1 = (y0 + 1) % cells;
      double ty = fy - std::floor(fy);
      ty = ty * ty * (3 - 2 * ty);
      for (int x = 0; x < size; ++x) {
        const double fx = static_cast<double>(x) * cells / size;
        const int x0 = static_cast<int>(fx) % cells, x1 = (x0 + 1) % cells;
        double tx = fx - std::floor(fx);
        tx = tx * tx * (3 - 2 * tx);
        const double a = lattice[y0 * cells + x0], b = lattice[y0 * cells + x1];
        const double c = lattice[y1 * cells + x0], d = lattice[y1 * cells + x1];
        acc.at<double>(y, x) += amp * ((a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty);
      }
    }
    norm += amp;
    amp *= 0.6;
  }
  cv::Mat out(size, size, CV_8UC3);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double k = 1.0 + contrast * acc.at<double>(y, x) / norm * 1.6;
      auto ch = [&](double c) { return cv::saturate_cast<uchar>(255.0 * std::clamp(c * k, 0.0, 1.0)); };
      out.at<cv::Vec3b>(y, x) = cv::Vec3b(ch(base.b), ch(base.g), ch(base.r));
    }
  return out;
}

SceneGeometry buildGeometry(const World& world, double cylinder_tolerance) {
  SceneGeometry g;
  g.background = world.background;
  Builder b(g);
  std::uint64_t tex_seed = world.seed * 1000003ULL + 17;

  auto surfaceTexture = [&](const Surface& s) -> int {
    if (s.texture == "noise") return b.texture(noiseTexture(tex_seed++, 256, s.color, 0.35));
    if (!s.texture_image.empty()) return b.texture(s.texture_image);
    return -1;
  };

  for (std::size_t i = 0; i < world.walls.size(); ++i) {
    const Wall& w = world.walls[i];
    const Vector2d d = w.to - w.from;
    const double yaw = std::atan2(d.y(), d.x());
    const int own = b.owner("wall[" + std::to_string(i) + "]");
    b.prism(rectangle((w.from + w.to) / 2, d.norm(), w.thickness, yaw), 0.0, w.height, w.surface,
            surfaceTexture(w.surface), own);
  }

  for (std::size_t i = 0; i < world.obstacles.size(); ++i) {
    const Obstacle& o = world.obstacles[i];
    const int own = b.owner("obstacle[" + std::to_string(i) + "]");
    Surface s;
    s.color = o.color;
    if (o.type == ObstacleType::Box) {
      b.prism(rectangle(o.center, o.size.x(), o.size.y(), o.yaw), 0.0, o.size.z(), s, -1, own);
    } else {
      const int n = cylinderFacets(o.radius, cylinder_tolerance);
      // vertices slightly outside the circle so that the polygon departs from it equally
      // outwards (at the vertices) and inwards (mid-edge): |error| <= tolerance / 2
      const double rv = o.radius * 2.0 / (1.0 + std::cos(M_PI / n));
      std::vector<Vector2d> base;
      for (int k = 0; k < n; ++k) {
        const double a = 2.0 * M_PI * k / n;
        base.push_back(o.center + rv * Vector2d(std::cos(a), std::sin(a)));
      }
      b.prism(base, 0.0, o.height, s, -1, own);
    }
  }

  for (std::size_t i = 0; i < world.posters.size(); ++i) {
    const Poster& p = world.posters[i];
    const int own = b.owner("poster[" + std::to_string(i) + "]");
    // MRPT textures repeat: bilinear sampling at an edge would blend in the opposite edge.
    // Replicate a border and map the poster to the inner image only.
    constexpr int kPad = 2;
    cv::Mat padded;
    cv::copyMakeBorder(p.image_bgr, padded, kPad, kPad, kPad, kPad, cv::BORDER_REPLICATE);
    const int tex = b.texture(padded);
    const double u0 = double(kPad) / padded.cols, u1 = 1.0 - u0;
    const double v0 = double(kPad) / padded.rows, v1 = 1.0 - v0;
    // ccw seen from the front: bottom-left, bottom-right, top-right, top-left
    const auto c = posterCorners(p);  // TL, TR, BR, BL
    b.quad({c[3], c[2], c[1], c[0]},
           {Vector2d(u0, v1), Vector2d(u1, v1), Vector2d(u1, v0), Vector2d(u0, v0)}, Color{1, 1, 1}, tex, false, own);
  }

  // floor: large enough to cover everything, textured or flat; never solid
  Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const auto& t : g.triangles)
    if (t.solid)
      for (const auto& v : t.v) {
        lo = lo.cwiseMin(v.head<2>());
        hi = hi.cwiseMax(v.head<2>());
      }
  if (lo.x() > hi.x()) {  // no solid geometry
    lo = Vector2d(-10, -10);
    hi = Vector2d(10, 10);
  }
  g.min = lo;
  g.max = hi;
  {
    const Vector2d flo = lo - Vector2d(20, 20), fhi = hi + Vector2d(20, 20);
    const int own = b.owner("floor");
    const int tex = surfaceTexture(world.floor);
    const double ts = world.floor.texture_size;
    b.quad({Vector3d(flo.x(), flo.y(), 0), Vector3d(fhi.x(), flo.y(), 0), Vector3d(fhi.x(), fhi.y(), 0),
            Vector3d(flo.x(), fhi.y(), 0)},
           {Vector2d(flo.x() / ts, -flo.y() / ts), Vector2d(fhi.x() / ts, -flo.y() / ts),
            Vector2d(fhi.x() / ts, -fhi.y() / ts), Vector2d(flo.x() / ts, -fhi.y() / ts)},
           tex >= 0 ? Color{1, 1, 1} : world.floor.color, tex, false, own);
  }
  return g;
}

}  // namespace vs_nav_sim
