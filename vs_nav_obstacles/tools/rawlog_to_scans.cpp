// rawlog_to_scans: exports the 2-D laser scans of an MRPT rawlog (real SICK and Hokuyo
// scans ship in Debian's mrpt-common, /usr/share/mrpt/datasets) to the text format that
// obstacles_offline --scans reads: one scan per line,
//   angle_min angle_increment range_min range_max n r_0 ... r_{n-1}
// (counter-clockwise; invalid readings written as nan).
//
//   rosrun vs_nav_obstacles rawlog_to_scans IN.rawlog OUT.txt [--max N]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CRawlog.h>
#include <mrpt/obs/CSensoryFrame.h>

namespace {

bool write(std::ostream& os, const mrpt::obs::CObservation2DRangeScan& s) {
  const std::size_t n = s.getScanSize();
  if (n < 2) return false;
  const double inc = s.aperture / static_cast<double>(n - 1);
  os << -0.5 * s.aperture << ' ' << inc << ' ' << 0.0 << ' ' << s.maxRange << ' ' << n;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = s.rightToLeft ? k : n - 1 - k;  // counter-clockwise order
    const float r = s.getScanRange(i);
    if (s.getScanRangeValidity(i) && std::isfinite(r) && r > 0) os << ' ' << r;
    else os << " nan";
  }
  os << '\n';
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: rawlog_to_scans IN.rawlog OUT.txt [--max N]\n";
    return 2;
  }
  std::size_t max = static_cast<std::size_t>(-1);
  if (argc >= 5 && std::string(argv[3]) == "--max") max = static_cast<std::size_t>(std::atol(argv[4]));
  mrpt::obs::CRawlog log;
  if (!log.loadFromRawLogFile(argv[1])) {
    std::cerr << "rawlog_to_scans: cannot read " << argv[1] << "\n";
    return 2;
  }
  std::ofstream out(argv[2]);
  if (!out) {
    std::cerr << "rawlog_to_scans: cannot write " << argv[2] << "\n";
    return 2;
  }
  out.precision(9);
  out << "# 2-D scans from " << argv[1] << "\n";
  std::size_t count = 0;
  for (std::size_t i = 0; i < log.size() && count < max; ++i) {
    if (log.getType(i) == mrpt::obs::CRawlog::etSensoryFrame) {
      for (const auto& o : *log.getAsObservations(i))
        if (auto s = dynamic_cast<const mrpt::obs::CObservation2DRangeScan*>(o.get()))
          if (count < max && write(out, *s)) ++count;
    } else if (log.getType(i) == mrpt::obs::CRawlog::etObservation) {
      if (auto s = dynamic_cast<const mrpt::obs::CObservation2DRangeScan*>(log.getAsObservation(i).get()))
        if (write(out, *s)) ++count;
    }
  }
  std::cerr << "rawlog_to_scans: " << count << " scans written to " << argv[2] << "\n";
  return count > 0 ? 0 : 1;
}
