// obstacles_offline: the LaserObstacles pipeline over every scan of a bag, or of a text
// file (one scan per line), written as JSON with per-stage times.
//
// (rosrun vs_nav_obstacles obstacles_offline --help)
//
// Text scans: one per line, as scan_text.h parses them.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>

#include "../src/ros/conversions.h"
#include "vs_nav_obstacles/scan_text.h"
#include "vs_nav_common/cli.h"

using namespace vs_nav_obstacles;
namespace cli = vs_nav_common::cli;

namespace {

/// A file the tool cannot use (main reports it with the usage, exit 2).
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Item {
  double stamp = 0.0;
  std::string where;
  ScanInput scan;
  std::string parse_error;
};

std::vector<Item> readText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open scans file '" + path + "'");
  std::vector<Item> out;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    ScanTextLine t = parseScanLine(line);
    if (t.comment) continue;
    Item it;
    it.where = path + ":" + std::to_string(lineno);
    it.scan = std::move(t.scan);
    it.parse_error = t.error;
    it.stamp = out.size();
    out.push_back(std::move(it));
  }
  return out;
}

std::vector<Item> readBag(const std::string& path, const std::string& topic) {
  std::vector<Item> out;
  try {
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    for (const auto& m : view) {
      const auto s = m.instantiate<sensor_msgs::LaserScan>();
      if (!s) continue;
      Item it;
      it.stamp = s->header.stamp.toSec();
      it.where = topic + " @ " + std::to_string(it.stamp);
      it.scan = toScanInput(*s);
      out.push_back(std::move(it));
    }
  } catch (const rosbag::BagException& e) {
    throw InputError(std::string("cannot read bag: ") + e.what());
  }
  if (out.empty()) throw InputError("no sensor_msgs/LaserScan on '" + topic + "' in " + path);
  return out;
}

void points(std::ostream& os, const Points& p) {
  os << '[';
  for (std::size_t i = 0; i < p.size(); ++i) os << (i ? "," : "") << '[' << p[i].x() << ',' << p[i].y() << ']';
  os << ']';
}

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) o += c;
  }
  return o;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::string bag, topic = "/scan", scans, out_path;
  Pose2D laser;
  ExtractorParams params;
  std::string laser_text;
  std::vector<std::string> sets;
  cli::Command cmd("obstacles_offline", "(--bag IN.bag [--topic /scan] | --scans FILE) [--out OUT.json] [options]",
                   "The LaserObstacles pipeline over every scan of a bag or of a text file (one scan per line:\n"
                   "angle_min angle_increment range_min range_max n r_0 ... r_{n-1}, rad and m, inf/nan allowed, '#' comments),\n"
                   "written as JSON with per-stage times.");
  cmd.add()("bag", cli::po::value(&bag), "a bag with sensor_msgs/LaserScan")
      ("topic", cli::po::value(&topic)->default_value(topic), "the scan topic in the bag")
      ("scans", cli::po::value(&scans), "a text file of scans")
      ("out", cli::po::value(&out_path), "the JSON file (default: stdout)")
      ("laser-pose", cli::po::value(&laser_text), "x,y,yaw of the laser in the base frame, m and rad (default 0,0,0)")
      ("set", cli::po::value(&sets)->composing(), "name=value of an ExtractorParams field (isolated_jump, sef_threshold, min_cluster_points, "
       "merge_angle_threshold, merge_small_distance, merge_large_distance, split_threshold, convex_threshold, refine_segments); repeatable");
  cmd.parse(argc, argv);
  if (!laser_text.empty()) {
    const auto v = cli::numbers(cmd, laser_text, 3, "--laser-pose");
    laser.x = v[0], laser.y = v[1], laser.theta = v[2];
  }
  for (const std::string& kv : sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) cmd.fail("--set wants name=value");
    const std::string k = kv.substr(0, eq);
    char* end;
    const double v = std::strtod(kv.c_str() + eq + 1, &end);
    if (end == kv.c_str() + eq + 1 || *end) cmd.fail("--set " + k + ": '" + kv.substr(eq + 1) + "' is not a number");
    if (k == "isolated_jump") params.isolated_jump = v;
    else if (k == "sef_threshold") params.sef_threshold = v;
    else if (k == "min_cluster_points") params.min_cluster_points = static_cast<int>(v);
    else if (k == "merge_angle_threshold") params.merge.angle_threshold = v;
    else if (k == "merge_small_distance") params.merge.small_distance = v;
    else if (k == "merge_large_distance") params.merge.large_distance = v;
    else if (k == "split_threshold") params.split_threshold = v;
    else if (k == "convex_threshold") params.convex_threshold = v;
    else if (k == "refine_segments") params.refine_segments = v != 0;
    else cmd.fail("unknown parameter '" + k + "'");
  }
  if (bag.empty() == scans.empty()) cmd.fail("give exactly one of --bag and --scans");
  const std::string err = validate(params);
  if (!err.empty()) cmd.fail("bad parameters: " + err);
  std::vector<Item> items;
  try {
    items = bag.empty() ? readText(scans) : readBag(bag, topic);
  } catch (const InputError& e) {
    cmd.fail(e.what());
  }

  std::ofstream file;
  if (!out_path.empty()) {
    file.open(out_path);
    if (!file) cmd.fail("cannot write '" + out_path + "'");
  }
  std::ostream& os = out_path.empty() ? std::cout : file;
  os << std::setprecision(6) << "{\"source\":\"" << esc(bag.empty() ? scans : bag) << "\",\"scans\":[";
  ObstacleExtractor ex(params);
  std::vector<double> totals;
  std::size_t n_obstacles = 0, n_bad = 0;
  for (std::size_t k = 0; k < items.size(); ++k) {
    const Item& it = items[k];
    os << (k ? "," : "") << "\n{\"index\":" << k << ",\"stamp\":" << std::setprecision(12) << it.stamp
       << std::setprecision(6) << ",\"beams\":" << it.scan.ranges.size();
    if (!it.parse_error.empty()) {
      ++n_bad;
      os << ",\"status\":\"" << esc(it.where + ": " + it.parse_error) << "\",\"obstacles\":[]}";
      continue;
    }
    const Extraction r = ex.extract(it.scan, laser);
    if (r.status != ScanStatus::kOk) ++n_bad;
    totals.push_back(r.times.total);
    n_obstacles += r.obstacles.size();
    const auto& t = r.times;
    os << ",\"status\":\"" << esc(statusText(r.status, r.message)) << "\",\"times_us\":{\"points\":" << t.points
       << ",\"filter\":" << t.filter << ",\"segment\":" << t.segment << ",\"merge\":" << t.merge
       << ",\"polygon\":" << t.polygon << ",\"convex\":" << t.convex << ",\"spline\":" << t.spline
       << ",\"total\":" << t.total << "},\"obstacles\":[";
    for (std::size_t i = 0; i < r.obstacles.size(); ++i) {
      const auto& o = r.obstacles[i];
      os << (i ? "," : "") << "{\"id\":" << o.id << ",\"first_beam\":" << o.first_beam << ",\"last_beam\":"
         << o.last_beam << ",\"points\":";
      points(os, o.points);
      os << ",\"polygon\":";
      points(os, o.polygon);
      os << ",\"convex_chain\":";
      points(os, o.convex);
      os << ",\"control_points\":";
      points(os, o.spline.controlPoints());
      os << ",\"curve\":";
      points(os, o.spline.sample(10));
      os << ",\"closest\":[" << o.closest.point.x() << "," << o.closest.point.y() << "],\"distance\":"
         << o.closest.distance << ",\"free_side\":" << o.free_side << "}";
    }
    os << "]}";
  }
  os << "\n],\"summary\":{\"scans\":" << items.size() << ",\"unusable\":" << n_bad << ",\"obstacles\":" << n_obstacles
     << ",\"median_total_us\":" << median(totals) << "}}\n";
  std::cerr << "obstacles_offline: " << items.size() << " scans (" << n_bad << " unusable), " << n_obstacles
            << " obstacles, median " << median(totals) << " us per scan" << (out_path.empty() ? "" : ", wrote " + out_path)
            << "\n";
  return 0;
}
