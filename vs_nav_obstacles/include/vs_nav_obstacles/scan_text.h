// A laser scan as one line of text (obstacles_offline's scans files, the fuzzers' inputs):
//   angle_min angle_increment range_min range_max n r_0 ... r_{n-1}
// rad, m, whitespace-separated, inf and nan allowed; a blank line or one starting with '#'
// is a comment. No ROS.
#pragma once

#include <string>

#include "vs_nav_obstacles/scan.h"

namespace vs_nav_obstacles {

struct ScanTextLine {
  bool comment = false;  ///< blank or '#': no scan, no error
  ScanInput scan;        ///< when error is empty and not a comment
  std::string error;     ///< what is wrong with the line ("" : parsed)
};

/// The most readings a line may give (a 0.1 deg laser all round has 3600)
constexpr std::size_t kMaxTextRanges = 100000;

/// Parses one line; the scan's geometry is not checked here (validateScan does).
ScanTextLine parseScanLine(const std::string& line);

}  // namespace vs_nav_obstacles
