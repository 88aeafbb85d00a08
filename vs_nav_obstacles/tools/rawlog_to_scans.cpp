// rawlog_to_scans: exports the 2-D laser scans of an MRPT rawlog (real SICK and Hokuyo
// scans ship in Debian's mrpt-common, /usr/share/mrpt/datasets) to the text format that
// obstacles_offline --scans reads: one scan per line,
//   angle_min angle_increment range_min range_max n r_0 ... r_{n-1}
// (counter-clockwise; invalid readings written as nan).
//
//   rosrun vs_nav_obstacles rawlog_to_scans IN.rawlog OUT.txt [--max N]   (--help)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CRawlog.h>
#include <mrpt/obs/CSensoryFrame.h>

#include "vs_nav_common/cli.h"

namespace cli = vs_nav_common::cli;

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
  std::string in_path, out_path;
  std::size_t max = static_cast<std::size_t>(-1);
  cli::Command cmd("rawlog_to_scans", "IN.rawlog OUT.txt [--max N]",
                   "The 2-D laser scans of an MRPT rawlog (real SICK and Hokuyo scans: /usr/share/mrpt/datasets) in the\n"
                   "text format obstacles_offline --scans reads (counter-clockwise, invalid readings nan).");
  cmd.add()("in", cli::po::value(&in_path)->required(), "the rawlog")
      ("out", cli::po::value(&out_path)->required(), "the text file")
      ("max", cli::po::value(&max), "write at most this many scans");
  cmd.positional("in").positional("out");
  cmd.parse(argc, argv);
  mrpt::obs::CRawlog log;
  if (!log.loadFromRawLogFile(in_path)) cmd.fail("cannot read " + in_path);
  std::ofstream out(out_path);
  if (!out) cmd.fail("cannot write " + out_path);
  out.precision(9);
  out << "# 2-D scans from " << in_path << "\n";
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
  std::cerr << "rawlog_to_scans: " << count << " scans written to " << out_path << "\n";
  return count > 0 ? 0 : 1;
}
