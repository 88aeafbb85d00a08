#include "vs_nav_obstacles/scan_text.h"

#include <cmath>
#include <algorithm>
#include <cstdlib>
#include <limits>
#include <vector>

namespace vs_nav_obstacles {

ScanTextLine parseScanLine(const std::string& line) {
  ScanTextLine out;
  const auto first = line.find_first_not_of(" \t\r");
  if (first == std::string::npos || line[first] == '#') {
    out.comment = true;
    return out;
  }
  std::vector<double> v;
  const char* p = line.c_str();
  const char* const stop = p + line.size();  // an embedded NUL ends strtod, not the line
  while (p < stop) {
    while (p < stop && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
    if (p >= stop) break;
    char* end = nullptr;
    const double d = std::strtod(p, &end);
    if (end == p || end > stop) {
      out.error = "not a number near '" + std::string(p, std::min<std::size_t>(12, stop - p)) + "'";
      return out;
    }
    if (v.size() > kMaxTextRanges + 5) {
      out.error = "more than " + std::to_string(kMaxTextRanges) + " ranges";
      return out;
    }
    v.push_back(d);
    p = end;
  }
  if (v.size() < 5) {
    out.error = "need angle_min angle_increment range_min range_max n and n ranges";
    return out;
  }
  // n checked as a double first: casting an out-of-range double is undefined
  const double n = v[4];
  if (!(n >= 0 && n <= static_cast<double>(kMaxTextRanges) && n == std::floor(n)) ||
      v.size() != 5 + static_cast<std::size_t>(n)) {
    out.error = "n = " + std::to_string(n) + " but " + std::to_string(v.size() - 5) + " ranges follow";
    return out;
  }
  const auto count = static_cast<std::size_t>(n);
  out.scan.angle_min = v[0];
  out.scan.angle_increment = v[1];
  out.scan.range_min = v[2];
  out.scan.range_max = v[3];
  out.scan.angle_max = v[0] + (count > 0 ? (count - 1) * v[1] : 0.0);
  out.scan.ranges.reserve(count);
  // beyond float's range is out of any laser's: inf (a narrowing cast there is undefined)
  for (std::size_t k = 0; k < count; ++k) {
    const double r = v[5 + k];
    out.scan.ranges.push_back(std::abs(r) > std::numeric_limits<float>::max() && std::isfinite(r)
                                  ? std::copysign(std::numeric_limits<float>::infinity(), r)
                                  : static_cast<float>(r));
  }
  return out;
}

}  // namespace vs_nav_obstacles
