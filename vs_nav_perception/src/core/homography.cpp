#include "vs_nav_perception/homography.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/SVD>
#include <opencv2/calib3d.hpp>

namespace vs_nav_perception {
namespace {

/// Hartley normalisation: centroid at the origin, mean distance sqrt(2).
Mat3 normaliser(const std::vector<Vec2>& p) {
  Vec2 c = Vec2::Zero();
  for (const auto& q : p) c += q;
  c /= double(p.size());
  double d = 0;
  for (const auto& q : p) d += (q - c).norm();
  d /= double(p.size());
  const double s = d > 1e-12 ? std::sqrt(2.0) / d : 1.0;
  Mat3 T;
  T << s, 0, -s * c.x(), 0, s, -s * c.y(), 0, 0, 1;
  return T;
}

int adaptiveCount(double inlier_ratio, int n, double p) {
  // (1.37) with the logarithm it lost in typesetting: k = log(1-p) / log(1-w^n)
  const double wn = std::pow(std::clamp(inlier_ratio, 1e-12, 1.0), n);
  if (wn >= 1.0 - 1e-12) return 1;
  const double k = std::log(1.0 - p) / std::log(1.0 - wn);
  return std::isfinite(k) ? static_cast<int>(std::min(1e9, std::ceil(k))) : 1000000000;
}

/// Gauss-Newton with Huber weights on the transfer error in pixels of the constrained model
/// x2 = (h11 x + h13) / (h31 x + h33), y2 = y / (h31 x + h33) (h22 = 1), over the inliers:
/// the algebraic least squares of (1.46) gives far-from-centre matches a leverage that one
/// stray match can use to move the poster's corners by a pixel.
Mat3 refineConstrained(const Mat3& H0, const std::vector<Vec2>& x1, const std::vector<Vec2>& x2,
                       const std::vector<char>& mask, double fx, double fy) {
  Eigen::Vector4d h(H0(0, 0), H0(0, 2), H0(2, 0), H0(2, 2));
  h /= H0(1, 1);
  constexpr double kHuber = 1.0;  // px
  for (int it = 0; it < 10; ++it) {
    Eigen::Matrix4d JtJ = Eigen::Matrix4d::Zero();
    Eigen::Vector4d Jtr = Eigen::Vector4d::Zero();
    for (std::size_t i = 0; i < x1.size(); ++i) {
      if (!mask[i]) continue;
      const double x = x1[i].x(), y = x1[i].y();
      const double w = h(2) * x + h(3);
      if (std::abs(w) < 1e-9) continue;
      const double u = (h(0) * x + h(1)) / w, v = y / w;
      const double ru = fx * (u - x2[i].x()), rv = fy * (v - x2[i].y());
      // d(u)/dh = [x/w, 1/w, -u x/w, -u/w]; d(v)/dh = [0, 0, -v x/w, -v/w]
      const Eigen::Vector4d Ju = fx * Eigen::Vector4d(x / w, 1 / w, -u * x / w, -u / w);
      const Eigen::Vector4d Jv = fy * Eigen::Vector4d(0, 0, -v * x / w, -v / w);
      const double e = std::hypot(ru, rv);
      const double wt = e <= kHuber ? 1.0 : kHuber / e;
      JtJ += wt * (Ju * Ju.transpose() + Jv * Jv.transpose());
      Jtr += wt * (Ju * ru + Jv * rv);
    }
    const Eigen::Vector4d dh = JtJ.ldlt().solve(-Jtr);
    if (!dh.allFinite()) break;
    h += dh;
    if (dh.norm() < 1e-12 * h.norm()) break;
  }
  Mat3 H;
  H << h(0), 0, h(1), 0, 1, 0, h(2), 0, h(3);
  return H.allFinite() ? H : H0;
}

}  // namespace

HomographyMethod parseMethod(const std::string& s, bool* ok) {
  if (ok) *ok = true;
  if (s == "2pt" || s == "2-point" || s == "constrained") return HomographyMethod::kTwoPoint;
  if (s == "4pt" || s == "4-point") return HomographyMethod::kFourPoint;
  if (s == "4pt-loop") return HomographyMethod::kFourPointLoop;
  if (ok) *ok = false;
  return HomographyMethod::kTwoPoint;
}

bool constrainedHomography(const std::vector<Vec2>& x1, const std::vector<Vec2>& x2, Mat3& H) {
  const std::size_t n = x1.size();
  if (n < 2 || x2.size() != n) return false;
  Eigen::MatrixXd A(2 * n, 5);
  for (std::size_t i = 0; i < n; ++i) {
    const double X1 = x1[i].x(), Y1 = x1[i].y(), Z1 = 1.0;
    const double X2 = x2[i].x(), Y2 = x2[i].y(), Z2 = 1.0;
    // (1.45), unknowns h_r = [h11 h13 h22 h31 h33]
    A.row(2 * i) << 0, 0, -Y1 * Z2, X1 * Y2, Z1 * Y2;
    A.row(2 * i + 1) << X1 * Z2, Z1 * Z2, 0, -X1 * X2, -Z1 * X2;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  // rank 4 needed for a unique null vector (two matches give exactly 4 equations)
  if (!(s(0) > 0) || s(std::min<Eigen::Index>(3, s.size() - 1)) < 1e-10 * s(0)) return false;
  const Eigen::VectorXd h = svd.matrixV().col(4);  // (1.46): the last right singular vector
  H << h(0), 0, h(1), 0, h(2), 0, h(3), 0, h(4);
  if (!H.allFinite() || std::abs(h(2)) < 1e-12) return false;
  H /= h(2);  // h22 = λ (1.40): scale so that the middle entry is 1
  return true;
}

bool generalHomography(const std::vector<Vec2>& x1, const std::vector<Vec2>& x2, Mat3& H) {
  const std::size_t n = x1.size();
  if (n < 4 || x2.size() != n) return false;
  const Mat3 T1 = normaliser(x1), T2 = normaliser(x2);
  Eigen::MatrixXd A(2 * n, 9);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 a = T1 * Vec3(x1[i].x(), x1[i].y(), 1), b = T2 * Vec3(x2[i].x(), x2[i].y(), 1);
    A.row(2 * i) << 0, 0, 0, -b.z() * a.x(), -b.z() * a.y(), -b.z() * a.z(), b.y() * a.x(), b.y() * a.y(), b.y() * a.z();
    A.row(2 * i + 1) << b.z() * a.x(), b.z() * a.y(), b.z() * a.z(), 0, 0, 0, -b.x() * a.x(), -b.x() * a.y(), -b.x() * a.z();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  if (!(s(0) > 0) || s(7) < 1e-10 * s(0)) return false;
  const Eigen::VectorXd h = svd.matrixV().col(8);
  Mat3 Hn;
  Hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  H = T2.inverse() * Hn * T1;
  if (!H.allFinite() || std::abs(H(2, 2)) < 1e-15) return false;
  H /= H(2, 2);
  return true;
}

HomographyResult estimateHomography(const std::vector<Vec2>& m1, const std::vector<Vec2>& m2, const Intrinsics& K,
                                    const RansacParams& params) {
  HomographyResult r;
  const std::size_t n = m1.size();
  r.inlier.assign(n, 0);
  const bool two = params.method == HomographyMethod::kTwoPoint;
  const int minimal = two ? 2 : 4;
  if (n < static_cast<std::size_t>(minimal) || m2.size() != n) return r;
  const Mat3 Kmat = K.K(), Kinv = K.Kinv();
  const double th2 = params.threshold * params.threshold;

  auto score = [&](const Mat3& G, std::vector<char>* mask) {
    int count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double w;
      const Vec2 p = transfer(G, m1[i], &w);
      const bool in = w > 0 && (p - m2[i]).squaredNorm() < th2;
      count += in;
      if (mask) (*mask)[i] = in;
    }
    return count;
  };

  if (params.method == HomographyMethod::kFourPoint) {
    std::vector<cv::Point2f> a, b;
    for (std::size_t i = 0; i < n; ++i) {
      a.emplace_back(float(m1[i].x()), float(m1[i].y()));
      b.emplace_back(float(m2[i].x()), float(m2[i].y()));
    }
    cv::Mat mask;
    const cv::Mat H = cv::findHomography(a, b, cv::RANSAC, params.threshold, mask, params.max_iterations, params.confidence);
    if (H.empty()) return r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r.G(i, j) = H.at<double>(i, j);
    r.inliers = score(r.G, &r.inlier);
    r.hypotheses = std::min(params.max_iterations, adaptiveCount(double(r.inliers) / n, 4, params.confidence));
    r.H_N = Kinv * r.G * Kmat;
    r.found = r.inliers >= 4;
    return r;
  }

  std::vector<Vec2> x1(n), x2(n);
  for (std::size_t i = 0; i < n; ++i) {
    x1[i] = K.normalize(m1[i]);
    x2[i] = K.normalize(m2[i]);
  }
  // the model fitted on the matches of `mask` (the constrained one also refined, when asked)
  auto fitOn = [&](const std::vector<char>& mask, bool refine, Mat3& G) {
    std::vector<Vec2> a, b;
    for (std::size_t i = 0; i < n; ++i)
      if (mask[i]) {
        a.push_back(two ? x1[i] : m1[i]);
        b.push_back(two ? x2[i] : m2[i]);
      }
    if (two) {
      Mat3 H_N;
      if (!constrainedHomography(a, b, H_N)) return false;
      if (refine) H_N = refineConstrained(H_N, a, b, std::vector<char>(a.size(), 1), K.fx, K.fy);
      G = Kmat * H_N * Kinv;  // (1.29)
    } else if (!generalHomography(a, b, G)) {
      return false;
    }
    return G.allFinite();
  };
  std::mt19937_64 rng(params.seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  int best = 0, limit = params.max_iterations;
  Mat3 best_G = Mat3::Identity();
  std::vector<Vec2> s1(minimal), s2(minimal);
  std::vector<std::size_t> idx(minimal);
  bool degenerate = false;
  for (int it = 0; it < limit && !degenerate; ++it) {
    ++r.hypotheses;
    // a minimal sample of distinct matches, not bunched together in the reference; bounded:
    // matches whose reference points all lie within 5 px of each other (many image points
    // matched to one reference keypoint) have no such sample, and an unbounded draw spun
    // for ever there (the detector's thread at 100 %, the nodelet manager unkillable)
    for (int k = 0; k < minimal && !degenerate; ++k) {
      bool ok = false;
      for (int tries = 0; !ok && tries < 1000; ++tries) {
        idx[k] = pick(rng);
        ok = true;
        for (int j = 0; j < k; ++j) ok = ok && idx[j] != idx[k] && (m1[idx[j]] - m1[idx[k]]).squaredNorm() > 25.0;
      }
      degenerate = !ok;
      s1[k] = two ? x1[idx[k]] : m1[idx[k]];
      s2[k] = two ? x2[idx[k]] : m2[idx[k]];
    }
    if (degenerate) break;
    Mat3 G;
    if (two) {
      Mat3 H_N;
      if (!constrainedHomography(s1, s2, H_N)) continue;
      G = Kmat * H_N * Kinv;  // (1.29)
    } else if (!generalHomography(s1, s2, G)) {
      continue;
    }
    int c = score(G, nullptr);
    if (c > best) {
      // local optimisation (LO-RANSAC): refit the new best on its consensus and keep the
      // refit if it explains at least as much; a minimal sample's model is only roughly right
      std::vector<char> mask(n, 0);
      score(G, &mask);
      Mat3 refit;
      if (fitOn(mask, false, refit)) {
        const int c2 = score(refit, nullptr);
        if (c2 >= c) G = refit, c = c2;
      }
      best = c;
      best_G = G;
      r.first_success = it;
      limit = std::min(params.max_iterations, adaptiveCount(double(best) / n, minimal, params.confidence));
    }
  }
  if (best < minimal) return r;
  // least squares on all inliers, twice (the inlier set can grow with the better model)
  Mat3 G = best_G;
  std::vector<char> mask(n, 0);
  score(G, &mask);
  for (int pass = 0; pass < 2; ++pass) {
    Mat3 refined;
    if (!fitOn(mask, true, refined)) break;
    // a better fit may lose a match or two that the rougher model tolerated at its edge
    std::vector<char> m(n, 0);
    const int before = score(G, nullptr), after = score(refined, &m);
    if (after < before - std::max(2, before / 100)) break;
    G = refined;
    mask = m;
  }
  r.G = G / G(2, 2);
  r.H_N = Kinv * r.G * Kmat;
  if (two) r.H_N /= r.H_N(1, 1);
  r.inlier = mask;
  r.inliers = static_cast<int>(std::count(mask.begin(), mask.end(), 1));
  r.found = r.inliers >= minimal + 2;
  return r;
}

}  // namespace vs_nav_perception
