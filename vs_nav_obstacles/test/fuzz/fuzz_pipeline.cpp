// libFuzzer target over the whole obstacle core: arbitrary scan geometry and ranges (or a
// line of text for the text scan parser, scan_text.h), then every stage, the spline queries
// and collision prediction. Built with clang by tools/run_fuzz.sh
// (-fsanitize=fuzzer,address,undefined).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "vs_nav_obstacles/collision.h"
#include "vs_nav_obstacles/pipeline.h"
#include "vs_nav_obstacles/scan_text.h"

using namespace vs_nav_obstacles;

namespace {
float takeFloat(const uint8_t*& p, size_t& n) {
  float f = 0;
  if (n >= 4) {
    std::memcpy(&f, p, 4);
    p += 4;
    n -= 4;
  }
  return f;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const uint8_t* p = data;
  size_t n = size;
  ScanInput s;
  const uint8_t mode = n ? (n--, *p++) : 0;
  if (mode & 32) {
    // the rest is a line of text: parsed, then through the pipeline when it parses
    const ScanTextLine t = parseScanLine(std::string(reinterpret_cast<const char*>(p), n));
    if (t.comment && !t.error.empty()) __builtin_trap();
    if (!t.error.empty() || t.comment) return 0;
    if (t.scan.ranges.size() > kMaxTextRanges) __builtin_trap();
    s = t.scan;
  } else if (mode & 1) {
    // half of the inputs get a sane geometry so that the deeper stages are reached
    s.angle_increment = 2 * M_PI / 1024;
    s.angle_min = -0.5 * M_PI;
    s.range_min = 0.02;
    s.range_max = 5.0;
  } else {
    s.angle_min = takeFloat(p, n);
    s.angle_increment = takeFloat(p, n);
    s.range_min = takeFloat(p, n);
    s.range_max = takeFloat(p, n);
  }
  // ranges: quantised 16-bit values (dense, realistic) or raw floats (NaN, inf, denormals)
  while (!(mode & 32) && n >= 2 && s.ranges.size() < 4096) {
    if (mode & 2) {
      s.ranges.push_back(takeFloat(p, n));
    } else {
      uint16_t q;
      std::memcpy(&q, p, 2);
      p += 2;
      n -= 2;
      s.ranges.push_back(q == 0xffff ? INFINITY : q * (6.0f / 65535.0f));
    }
  }
  if (!(mode & 32)) s.angle_max = s.angle_min + (s.ranges.empty() ? 0.0 : (s.ranges.size() - 1) * s.angle_increment);
  if (mode & 4) s.intensities = s.ranges.size() / 2;
  ExtractorParams params;
  params.refine_segments = (mode & 8) != 0;
  ObstacleExtractor ex(params);
  const Extraction r = ex.extract(s, Pose2D{0.2, 0.0, (mode & 16) ? 0.3 : 0.0});
  std::vector<Points> pts;
  for (const auto& o : r.obstacles) {
    if (!isConvexFrom(o.convex, Vec2::Zero(), 1e-6)) __builtin_trap();
    for (const auto& v : o.convex)
      if (o.spline.project(v).distance > 1e-6 * (1 + v.norm())) __builtin_trap();
    const auto e = o.spline.pathErrors(Pose2D{0.1, -0.2, 0.4});
    if (!std::isfinite(e.delta_obs) || !std::isfinite(e.alpha_obs)) __builtin_trap();
    envelope(o.spline, 0.45, o.free_side, 5);
    pts.push_back(o.points);
  }
  predictCollision(
      pts, Pose2D{}, [](const Pose2D&, double t, double& v, double& w) { v = 0.4, w = t < 1 ? 0.5 : -0.5; }, 3.0, 0.1,
      0.35);
  return 0;
}
