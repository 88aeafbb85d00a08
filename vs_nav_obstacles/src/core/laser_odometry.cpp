#include "vs_nav_obstacles/laser_odometry.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace vs_nav_obstacles {

std::optional<Pose2D> poseAtStamp(const WheelPoses& poses, double t) {
  const auto [before, after] = poses.around(t);
  if (!before) return std::nullopt;  // before the first
  if (before->stamp == t) return before->value;
  if (!after) return std::nullopt;  // after the last
  return interpolate(before->value, after->value, vs_nav_common::fractionBetween(*before, *after, t));
}

std::string validate(const ScanMatchParams& p) {
  std::ostringstream e;
  if (!(p.max_correspondence > 0)) e << "match/max_correspondence must be > 0 m; ";
  if (!(p.max_iterations >= 1)) e << "match/max_iterations must be >= 1; ";
  if (!(p.search_beams >= 1)) e << "match/search_beams must be >= 1; ";
  if (!(p.min_paired_fraction >= 0 && p.min_paired_fraction <= 1)) e << "match/min_paired_fraction must be in [0, 1]; ";
  if (!(p.min_pairs >= 3)) e << "match/min_pairs must be >= 3; ";
  if (!(p.max_rms > 0)) e << "match/max_rms must be > 0 m; ";
  if (!(p.huber > 0)) e << "match/huber must be > 0 m; ";
  return e.str();
}

std::string validate(const LaserOdometryParams& p) {
  std::string e = validate(p.match);
  if (!(p.key_max_angle > 0 && p.key_max_angle < M_PI)) e += "key_max_angle must be in (0, pi) rad; ";
  if (!(p.key_max_distance > 0)) e += "key_max_distance must be > 0 m; ";
  if (!(p.max_heading_gap > 0)) e += "max_heading_gap must be > 0 rad; ";
  return e;
}

MatchScan matchScanOf(const ScanInput& s, ScanConverter& converter) {
  MatchScan m;
  if (validateScan(s, nullptr) != ScanStatus::kOk) return m;
  m.angle_min = s.angle_min;
  m.angle_increment = s.angle_increment;
  m.beams = static_cast<int>(s.ranges.size());
  std::vector<ScanPoint> points;
  converter.convert(s, Pose2D{}, points);  // (2.1), in the laser frame
  for (const ScanPoint& q : points) {
    m.points.push_back(q.laser.cast<double>());
    m.beam.push_back(q.beam);
  }
  return m;
}

MatchScan matchScanOf(const ScanInput& s) {
  ScanConverter converter;
  return matchScanOf(s, converter);
}

namespace {

/// The key scan's surface nearest q: the line fitted to the nearest key point's beam
/// neighbours (both sides, no depth jump; two adjacent points alone give a normal as noisy as
/// the ranges over their spacing: 1 cm over 2 cm at 3 m).
struct Line {
  Vec2 a, n;  ///< the neighbours' centroid and the unit normal
};

class LineFinder {
 public:
  static constexpr double kReach = 0.1;  ///< m: the line is fitted to the neighbours this far either side

  LineFinder(const MatchScan& key, const ScanMatchParams& p)
      : key_(key), p_(p), index_(static_cast<std::size_t>(key.beams), -1), lines_(key.points.size()), valid_(key.points.size(), false) {
    for (std::size_t i = 0; i < key.beam.size(); ++i) index_[static_cast<std::size_t>(key.beam[i])] = static_cast<int>(i);
    for (std::size_t i = 0; i < key.points.size(); ++i) {
      const Vec2& c = key.points[i];
      // the neighbours within kReach of the point, along the beams either side (a fixed
      // number of beams would span 3 cm of a wall at 0.5 m: noise, no line)
      const double step = std::max(1e-3, c.norm() * key.angle_increment);  // the beams' spacing there
      const int half = std::clamp(static_cast<int>(std::ceil(kReach / step)), 3, 40);
      Vec2 sum = Vec2::Zero();
      Eigen::Matrix2d sq = Eigen::Matrix2d::Zero();
      int n = 0;
      for (int j = key.beam[i] - half; j <= key.beam[i] + half; ++j) {
        if (j < 0 || j >= key.beams) continue;
        const int k = index_[static_cast<std::size_t>(j)];
        if (k < 0) continue;
        const Vec2& q = key.points[static_cast<std::size_t>(k)];
        if ((q - c).norm() > 1.2 * kReach) continue;  // beyond a depth jump, or too far along
        sum += q;
        sq += q * q.transpose();
        ++n;
      }
      if (n < 5) continue;
      const Vec2 mean = sum / n;
      const Eigen::Matrix2d cov = sq / n - mean * mean.transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es;
      es.computeDirect(cov);  // closed form for 2 x 2
      if (!(es.eigenvalues()(0) < 0.05 * es.eigenvalues()(1))) continue;  // no line there (a corner, noise)
      lines_[i] = Line{mean, es.eigenvectors().col(0)};
      valid_[i] = true;
    }
  }

  bool find(const Vec2& q, Line& line) const {
    double rel = wrapAngle(std::atan2(q.y(), q.x()) - key_.angle_min);
    if (rel < 0) rel += 2.0 * M_PI;  // beams counted from angle_min, all round
    const int b = static_cast<int>(std::lround(rel / key_.angle_increment));
    int best = -1;
    double best_d2 = p_.max_correspondence * p_.max_correspondence;
    for (int j = std::max(0, b - p_.search_beams); j <= std::min(key_.beams - 1, b + p_.search_beams); ++j) {
      const int i = index_[static_cast<std::size_t>(j)];
      if (i < 0) continue;
      const double d2 = (key_.points[static_cast<std::size_t>(i)] - q).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = i;
      }
    }
    if (best < 0 || !valid_[static_cast<std::size_t>(best)]) return false;
    line = lines_[static_cast<std::size_t>(best)];
    return true;
  }

 private:
  const MatchScan& key_;
  const ScanMatchParams& p_;
  std::vector<int> index_;  ///< beam -> point
  std::vector<Line> lines_;
  std::vector<bool> valid_;
};

}  // namespace

ScanMatch matchScans(const MatchScan& key, const MatchScan& cur, const Pose2D& guess, const ScanMatchParams& p) {
  ScanMatch out;
  out.T_key_cur = guess;
  if (key.points.size() < static_cast<std::size_t>(p.min_pairs) || cur.points.size() < static_cast<std::size_t>(p.min_pairs)) {
    out.reason = "too few points (key " + std::to_string(key.points.size()) + ", scan " + std::to_string(cur.points.size()) +
                 ", need " + std::to_string(p.min_pairs) + ")";
    return out;
  }
  if (!(key.angle_increment > 0) || key.beams <= 0) {
    out.reason = "the key scan has no geometry";
    return out;
  }
  const LineFinder lines(key, p);
  Eigen::Vector3d x(guess.x, guess.y, guess.theta);
  // a weak prior on the translation (the wheels' guess, 1 m against 1 cm per point): along a
  // corridor the point-to-line residuals leave it free (and only the rotation is used)
  const double prior_weight = std::pow(0.01 / 1.0, 2);
  auto pairsAt = [&](const Eigen::Vector3d& x, Eigen::Matrix3d* H, Eigen::Vector3d* g, double* sse, int* used) {
    const double c = std::cos(x(2)), s = std::sin(x(2));
    int n = 0;
    double e2 = 0;
    for (const Vec2& pt : cur.points) {
      const Vec2 Rp(c * pt.x() - s * pt.y(), s * pt.x() + c * pt.y());
      const Vec2 q = Rp + x.head<2>();
      Line l;
      if (!lines.find(q, l)) continue;
      const double r = l.n.dot(q - l.a);  // point-to-line residual
      ++n;
      if (std::abs(r) <= 3 * p.huber) e2 += r * r;
      if (!H) continue;
      const Eigen::Vector3d J(l.n.x(), l.n.y(), l.n.dot(Vec2(-Rp.y(), Rp.x())));
      const double w = std::abs(r) <= p.huber ? 1.0 : p.huber / std::abs(r);  // Huber
      *H += w * J * J.transpose();
      *g += w * J * r;
    }
    if (sse) *sse = e2;
    if (used) *used = n;
  };
  for (out.iterations = 0; out.iterations < p.max_iterations;) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    int n = 0;
    pairsAt(x, &H, &g, nullptr, &n);
    ++out.iterations;
    if (n < p.min_pairs) break;
    const double wp = prior_weight * n;
    H(0, 0) += wp;
    H(1, 1) += wp;
    g(0) += wp * (x(0) - guess.x);
    g(1) += wp * (x(1) - guess.y);
    const Eigen::Vector3d dx = H.ldlt().solve(-g);
    if (!dx.allFinite()) break;
    x += dx;
    if (dx.head<2>().norm() < 1e-6 && std::abs(dx(2)) < 1e-7) break;
  }
  double sse = 0;
  int n = 0;
  pairsAt(x, nullptr, nullptr, &sse, &n);
  out.pairs = n;
  out.rms = n > 0 ? std::sqrt(sse / n) : 0.0;
  out.T_key_cur = Pose2D{x(0), x(1), wrapAngle(x(2))};
  std::ostringstream why;
  if (!x.allFinite()) why << "the match diverged";
  else if (n < p.min_pairs) why << "too few pairs (" << n << " < " << p.min_pairs << ")";
  else if (n < p.min_paired_fraction * static_cast<double>(cur.points.size()))
    why << "too few of the scan's points paired (" << n << " of " << cur.points.size() << ")";
  else if (out.rms > p.max_rms) why << "point-to-line rms " << out.rms << " m > max_rms";
  out.reason = why.str();
  out.ok = out.reason.empty();
  return out;
}

LaserOdometry::LaserOdometry(const LaserOdometryParams& p, const Pose2D& laser_in_base) : p_(p), laser_in_base_(laser_in_base) {
  const std::string e = validate(p);
  if (!e.empty()) throw std::invalid_argument("laser odometry: " + e);
  if (!std::isfinite(laser_in_base.x) || !std::isfinite(laser_in_base.y) || !std::isfinite(laser_in_base.theta))
    throw std::invalid_argument("laser odometry: non-finite laser mount");
}

void LaserOdometry::reset() {
  started_ = false;
  key_ = MatchScan{};
}

LaserOdometry::Update LaserOdometry::addScan(const ScanInput& scan, const Pose2D& wheel) {
  Update u;
  MatchScan cur = matchScanOf(scan, converter_);
  if (!started_) {
    started_ = true;
    key_ = std::move(cur);
    key_pose_ = last_pose_ = key_wheel_ = last_wheel_ = wheel;
    T_key_last_ = Pose2D{};
    u.pose = wheel;
    u.new_key = true;
    u.reason = "first scan: the origin";
    u.heading_from_scans = true;
    return u;
  }
  const Pose2D step = between(last_wheel_, wheel);  // base_link, by the wheels
  const Pose2D& L = laser_in_base_;
  const Pose2D guess = compose(T_key_last_, compose(inverse(L), compose(step, L)));
  u.match = matchScans(key_, cur, guess, p_.match);
  const double wheel_turn = wrapAngle(wheel.theta - key_wheel_.theta);
  if (u.match.ok && std::abs(wrapAngle(u.match.T_key_cur.theta - wheel_turn)) > p_.max_heading_gap) {
    u.match.ok = false;
    u.match.reason = "the match turned " + std::to_string(u.match.T_key_cur.theta) + " rad, the wheels " +
                     std::to_string(wheel_turn) + " rad (max_heading_gap)";
  }
  if (u.match.ok) {
    // the match's rotation, the wheels' translation
    u.matched = u.heading_from_scans = true;
    u.pose = compose(last_pose_, step);
    u.pose.theta = wrapAngle(key_pose_.theta + u.match.T_key_cur.theta);
    T_key_last_ = u.match.T_key_cur;
  } else {
    u.pose = compose(last_pose_, step);
    u.reason = u.match.reason + ": the wheels' heading";
  }
  const Pose2D& m = u.match.T_key_cur;
  if (!u.matched || std::abs(m.theta) > p_.key_max_angle || std::hypot(m.x, m.y) > p_.key_max_distance) {
    key_ = std::move(cur);
    key_pose_ = u.pose;
    key_wheel_ = wheel;
    T_key_last_ = Pose2D{};
    u.new_key = true;
  }
  last_pose_ = u.pose;
  last_wheel_ = wheel;
  return u;
}

std::optional<Pose2D> LaserOdometry::poseAt(const Pose2D& wheel) const {
  if (!started_) return std::nullopt;
  return compose(last_pose_, between(last_wheel_, wheel));
}

}  // namespace vs_nav_obstacles
