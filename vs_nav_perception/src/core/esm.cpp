#include "vs_nav_perception/esm.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/imgproc.hpp>
#include <unsupported/Eigen/MatrixFunctions>

namespace vs_nav_perception {

std::string validate(const EsmParams& p) {
  std::ostringstream os;
  if (p.levels < 1 || p.levels > 6) os << "levels must be in 1..6; ";
  if (p.finest_level < 0 || p.finest_level >= p.levels) os << "finest_level must be in 0..levels-1; ";
  if (p.max_iterations < 1) os << "max_iterations must be >= 1; ";
  if (!(p.min_step > 0)) os << "min_step must be > 0; ";
  if (!(p.damping >= 0)) os << "damping must be >= 0; ";
  if (!(p.huber >= 0)) os << "huber must be >= 0; ";
  if (!(p.window_margin >= 0)) os << "window_margin must be >= 0; ";
  return os.str();
}

namespace {

constexpr double kMinTexture = 0.5;  // grey levels per pixel, the template's mean gradient

/// The inside of a convex quadrilateral (either orientation), at least `margin` from its
/// edges; the edges are taken once, the test runs for every pixel of a template.
class QuadInterior {
 public:
  explicit QuadInterior(const Quad& q) : q_(q) {
    double orient = 0;
    for (int k = 0; k < 4; ++k) orient += q[k].x() * q[(k + 1) % 4].y() - q[(k + 1) % 4].x() * q[k].y();
    s_ = orient >= 0 ? 1.0 : -1.0;
    for (int k = 0; k < 4; ++k) {
      e_[k] = q[(k + 1) % 4] - q[k];
      len_[k] = e_[k].norm();
    }
  }
  bool contains(double x, double y, double margin) const {
    for (int k = 0; k < 4; ++k) {
      if (len_[k] <= 0) return false;
      const double cross = s_ * (e_[k].x() * (y - q_[k].y()) - e_[k].y() * (x - q_[k].x())) / len_[k];
      if (cross < margin) return false;
    }
    return true;
  }

 private:
  Quad q_;
  Vec2 e_[4];
  double len_[4];
  double s_ = 1.0;
};

/// Bilinear read of three float images at (x, y), 0 <= x < cols - 1, 0 <= y < rows - 1.
inline void bilinear3(const cv::Mat& I, const cv::Mat& Ix, const cv::Mat& Iy, double x, double y, double* v,
                      double* vx, double* vy) {
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  const double w00 = (1 - fx) * (1 - fy), w01 = fx * (1 - fy), w10 = (1 - fx) * fy, w11 = fx * fy;
  auto read = [&](const cv::Mat& M) {
    const float* r0 = M.ptr<float>(y0) + x0;
    const float* r1 = M.ptr<float>(y0 + 1) + x0;
    return w00 * r0[0] + w01 * r0[1] + w10 * r1[0] + w11 * r1[1];
  };
  *v = read(I);
  *vx = read(Ix);
  *vy = read(Iy);
}

/// exp of the sl(3) element with coordinates d on the generators A1..A8 (Benhimane & Malis):
/// translations, shears, the two diagonal scalings, the two projective terms.
Mat3 expSL3(const double* d) {
  Mat3 A;
  A << d[4], d[2], d[0],
       d[3], -d[4] - d[5], d[1],
       d[6], d[7], d[5];
  return A.exp();
}

}  // namespace

bool EsmTemplate::build(const cv::Mat& image, const Quad& region, int max_samples, int levels, std::string* reason) {
  levels_.clear();
  auto fail = [&](const std::string& why) {
    levels_.clear();
    if (reason) *reason = why;
    return false;
  };
  if (image.empty() || image.type() != CV_8UC1) return fail("the template image is not 8-bit grey");
  if (region.size() != 4 || !isConvexQuad(region)) return fail("the template region is not a convex quadrilateral");
  if (max_samples < 16 || levels < 1) return fail("max_samples must be >= 16 and levels >= 1");
  const double area = std::abs(quadArea(region));
  if (area < 64) return fail("the template region is smaller than 8x8 px");
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18, cx = 0, cy = 0;
  for (const auto& c : region) {
    x0 = std::min(x0, c.x()), y0 = std::min(y0, c.y()), x1 = std::max(x1, c.x()), y1 = std::max(y1, c.y());
    cx += c.x() / 4, cy += c.y() / 4;
  }
  if (x0 < 0 || y0 < 0 || x1 > image.cols - 1 || y1 > image.rows - 1) return fail("the template region leaves the image");
  region_ = region;
  const double s = std::sqrt(area) / 2;
  N_ << 1 / s, 0, -cx / s, 0, 1 / s, -cy / s, 0, 0, 1;
  // the region's box with room for the pyramid's filter
  const int pad = 2 << std::min(levels, 6);
  const int ox = std::max(0, int(std::floor(x0)) - pad), oy = std::max(0, int(std::floor(y0)) - pad);
  const int ex = std::min(image.cols, int(std::ceil(x1)) + pad + 1), ey = std::min(image.rows, int(std::ceil(y1)) + pad + 1);
  cv::Mat level;
  image(cv::Rect(ox, oy, ex - ox, ey - oy)).convertTo(level, CV_32F);
  for (int k = 0; k < levels; ++k) {
    const double scale = std::ldexp(1.0, k);  // full-resolution pixels per pixel of this level
    if (std::sqrt(area) / scale < 8 || level.cols < 4 || level.rows < 4) break;
    Quad q;
    for (const auto& c : region) q.emplace_back((c.x() - ox) / scale, (c.y() - oy) / scale);
    const QuadInterior inside(q);
    const int step = std::max(1, int(std::ceil(std::sqrt(area / (scale * scale) / max_samples))));
    // in each step x step cell, the pixel with the strongest gradient: the most information
    // per sample, spread over the whole poster
    std::vector<Sample> samples;
    for (int ci = 1; ci < level.rows - 1; ci += step)
      for (int cj = 1; cj < level.cols - 1; cj += step) {
        double best = -1;
        Sample smp{};
        for (int i = ci; i < std::min(ci + step, level.rows - 1); ++i) {
          const float* r = level.ptr<float>(i);
          const float* up = level.ptr<float>(i - 1);
          const float* down = level.ptr<float>(i + 1);
          for (int j = cj; j < std::min(cj + step, level.cols - 1); ++j) {
            const double gx = 0.5 * (r[j + 1] - r[j - 1]), gy = 0.5 * (down[j] - up[j]);
            const double g2 = gx * gx + gy * gy;
            if (g2 <= best || !inside.contains(j, i, 0.5)) continue;
            best = g2;
            const double x = ox + scale * j, y = oy + scale * i;
            smp.xn = float((x - cx) / s);
            smp.yn = float((y - cy) / s);
            smp.T = r[j];
            // d T / d (normalised coordinate) = d T / d pixel * pixels per normalised unit
            smp.gx = float(gx * s / scale);
            smp.gy = float(gy * s / scale);
          }
        }
        if (best >= 0) samples.push_back(smp);
      }
    if (samples.size() < 16) break;
    if (k == 0) {
      double g = 0;  // mean gradient, grey levels per pixel
      for (const auto& smp : samples) g += std::hypot(smp.gx, smp.gy) * scale / s;
      if (g / samples.size() < kMinTexture) return fail("the template region has no texture to align on");
    }
    levels_.push_back(std::move(samples));
    cv::Mat next;
    cv::pyrDown(level, next);
    level = next;
  }
  if (levels_.empty()) return fail("the template region holds too few pixels");
  return true;
}

EsmResult EsmTemplate::align(const cv::Mat& image, const Mat3& H0, const EsmParams& p) const {
  EsmResult r;
  r.H = H0;
  if (levels_.empty()) {
    r.reason = "no template";
    return r;
  }
  if (image.empty() || image.type() != CV_8UC1) {
    r.reason = "the image is not 8-bit grey";
    return r;
  }
  if (!H0.allFinite()) {
    r.reason = "the initial homography is not finite";
    return r;
  }
  // the predicted region and the window read around it
  Quad q;
  for (const auto& c : region_) {
    double w = 0;
    q.push_back(transfer(H0, c, &w));
    if (!(w > 0) || !q.back().allFinite()) {
      r.reason = "the predicted region is behind the camera";
      return r;
    }
  }
  const double area = std::abs(quadArea(q));
  const double size = std::sqrt(area);
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (const auto& c : q) x0 = std::min(x0, c.x()), y0 = std::min(y0, c.y()), x1 = std::max(x1, c.x()), y1 = std::max(y1, c.y());
  const double m = p.window_margin * size + (2 << p.levels);
  const int ox = std::max(0, int(std::floor(x0 - m))), oy = std::max(0, int(std::floor(y0 - m)));
  const int ex = std::min(image.cols, int(std::ceil(x1 + m)) + 1), ey = std::min(image.rows, int(std::ceil(y1 + m)) + 1);
  if (ex - ox < 8 || ey - oy < 8) {
    r.reason = "the predicted region is outside the image";
    return r;
  }
  // the template level whose resolution is nearest the poster's in this image
  const double scale = size / std::sqrt(std::abs(quadArea(region_)));
  const int offset = int(std::lround(std::log2(1.0 / std::max(scale, 1e-6))));
  const int T_levels = int(levels_.size());

  std::vector<cv::Mat> I(1), Ix, Iy;
  image(cv::Rect(ox, oy, ex - ox, ey - oy)).convertTo(I[0], CV_32F);
  int L = p.levels;
  for (int k = 1; k < L; ++k) {
    if (I[k - 1].cols < 16 || I[k - 1].rows < 16) {
      L = k;
      break;
    }
    cv::Mat next;
    cv::pyrDown(I[k - 1], next);
    I.push_back(next);
  }
  Ix.resize(L);
  Iy.resize(L);

  const Mat3 Ninv = N_.inverse();
  Mat3 M = H0 * Ninv;  // normalised template coordinates -> image pixels
  double a = 0, b = 0;  // gain - 1, bias
  const int np = p.photometric ? 10 : 8;
  Quad corners_n;
  for (const auto& c : region_) corners_n.push_back(transfer(N_, c));
  const int finest = std::min(p.finest_level, L - 1);
  for (int li = L - 1; li >= finest; --li) {
    if (Ix[li].empty()) {
      cv::Sobel(I[li], Ix[li], CV_32F, 1, 0, 1, 0.5);
      cv::Sobel(I[li], Iy[li], CV_32F, 0, 1, 1, 0.5);
    }
    const cv::Mat &Il = I[li], &Ixl = Ix[li], &Iyl = Iy[li];
    const int lt = std::clamp(li + offset, 0, T_levels - 1);
    const auto& samples = levels_[lt];
    const double ls = std::ldexp(1.0, -li);
    Mat3 D;
    D << ls, 0, -ox * ls, 0, ls, -oy * ls, 0, 0, 1;
    const double xmax = Il.cols - 1.0, ymax = Il.rows - 1.0;
    bool level_converged = false;
    for (int it = 0; it < p.max_iterations; ++it) {
      const Mat3 K = D * M;
      Eigen::Matrix<double, 10, 10> A = Eigen::Matrix<double, 10, 10>::Zero();
      Eigen::Matrix<double, 10, 1> g = Eigen::Matrix<double, 10, 1>::Zero();
      double sq = 0;
      int used = 0;
      const double gain = 1 + a;
      for (const Sample& s : samples) {
        const double u = s.xn, v = s.yn;
        const double wx = K(0, 0) * u + K(0, 1) * v + K(0, 2), wy = K(1, 0) * u + K(1, 1) * v + K(1, 2),
                     wz = K(2, 0) * u + K(2, 1) * v + K(2, 2);
        if (!(wz > 0)) continue;
        const double x = wx / wz, y = wy / wz;
        if (!(x >= 0 && y >= 0 && x < xmax && y < ymax)) continue;
        double Iv, Igx, Igy;
        bilinear3(Il, Ixl, Iyl, x, y, &Iv, &Igx, &Igy);
        // the warped image's gradient in normalised template coordinates: grad I . dy/dx_n
        const double iz = 1 / wz;
        const double d00 = (K(0, 0) - x * K(2, 0)) * iz, d01 = (K(0, 1) - x * K(2, 1)) * iz;
        const double d10 = (K(1, 0) - y * K(2, 0)) * iz, d11 = (K(1, 1) - y * K(2, 1)) * iz;
        const double giu = Igx * d00 + Igy * d10, giv = Igx * d01 + Igy * d11;
        // ESM (1.54): the mean of the image's and the template's Jacobians
        const double G0 = 0.5 * (giu + gain * s.gx), G1 = 0.5 * (giv + gain * s.gy);
        double J[10] = {G0, G1, G0 * v, G1 * u, G0 * u - G1 * v, -G0 * u - 2 * G1 * v,
                        -(G0 * u + G1 * v) * u, -(G0 * u + G1 * v) * v, -s.T / 255.0, -1.0};
        const double res = Iv - gain * s.T - b;
        double w = 1;
        if (p.huber > 0 && std::abs(res) > p.huber) w = p.huber / std::abs(res);
        for (int i = 0; i < np; ++i) {
          const double wJi = w * J[i];
          g(i) += wJi * res;
          for (int j = i; j < np; ++j) A(i, j) += wJi * J[j];
        }
        sq += res * res;
        ++used;
      }
      r.visible = double(used) / samples.size();
      r.residual = used ? std::sqrt(sq / used) : 0.0;
      if (used < 2 * np) {
        r.reason = "too few of the template's pixels fall in the image";
        r.H = M * N_;
        return r;
      }
      for (int i = 0; i < np; ++i)
        for (int j = 0; j < i; ++j) A(i, j) = A(j, i);
      for (int i = 0; i < np; ++i) A(i, i) *= 1 + p.damping;
      for (int i = np; i < 10; ++i) A(i, i) = 1;  // without the lighting: its two unknowns stay 0
      const Eigen::Matrix<double, 10, 1> delta = -A.ldlt().solve(g);
      if (!delta.allFinite()) {
        r.reason = "the normal equations are singular (a template without texture?)";
        r.H = M * N_;
        return r;
      }
      const Mat3 M_new = M * expSL3(delta.data());
      if (!M_new.allFinite()) {
        r.reason = "the homography diverged";
        return r;
      }
      double step = 0;
      for (const auto& c : corners_n) step = std::max(step, (transfer(D * M_new, c) - transfer(K, c)).norm());
      M = M_new / M_new(2, 2);
      if (p.photometric) a += delta(8) / 255.0, b += delta(9);
      ++r.iterations;
      if (!(step < 1e6)) {
        r.reason = "the homography diverged";
        return r;
      }
      if (step < p.min_step) {
        level_converged = true;
        break;
      }
    }
    r.converged = level_converged;
  }
  r.H = M * N_;
  if (std::abs(r.H(2, 2)) > 1e-12) r.H /= r.H(2, 2);
  r.gain = 1 + a;
  r.bias = b;
  r.ok = r.H.allFinite();
  if (!r.ok) r.reason = "the homography diverged";
  return r;
}

}  // namespace vs_nav_perception
