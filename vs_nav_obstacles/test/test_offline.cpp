// The offline tools end to end: text scans (with comments, inf/nan and a bad line), a bag,
// and real SICK scans from Debian's mrpt-common converted from their rawlog.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>

namespace fs = std::filesystem;

namespace {

const std::string kBin = VS_NAV_OBSTACLES_BIN;
const fs::path kTmp = fs::temp_directory_path() / "vs_nav_obstacles_offline_test";

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run(const std::string& cmd) { return std::system((cmd + " 2>/dev/null").c_str()); }

}  // namespace

TEST(Offline, TextScans) {
  fs::create_directories(kTmp);
  const fs::path in = kTmp / "scans.txt", out = kTmp / "scans.json";
  {
    std::ofstream f(in);
    f << "# three scans: a wall 2 m ahead (180 deg, 361 beams), one unparsable line, a scan with inf/nan\n";
    f << -M_PI / 2 << ' ' << M_PI / 360 << " 0.02 80 361";
    for (int i = 0; i < 361; ++i) {
      const double a = -M_PI / 2 + i * M_PI / 360;
      f << ' ' << (std::abs(a) < 1.0 ? 2.0 / std::cos(a) : INFINITY);
    }
    f << "\n\n   # an indented comment\n";
    f << "0 0.01 0.02 5 3 1.0 1.0\n";  // n = 3 but two ranges
    f << "0 0.01 0.02 5 6 inf nan 1.0 1.0 1.0 -inf\n";
  }
  ASSERT_EQ(run(kBin + "/obstacles_offline --scans " + in.string() + " --out " + out.string()), 0);
  const std::string j = slurp(out);
  EXPECT_NE(j.find("\"scans\":3"), std::string::npos) << j.substr(0, 300);
  EXPECT_NE(j.find("\"unusable\":1"), std::string::npos);
  EXPECT_NE(j.find("n = 3.000000 but 2 ranges follow"), std::string::npos);
  EXPECT_NE(j.find("\"times_us\""), std::string::npos);
  EXPECT_NE(j.find("\"convex_chain\""), std::string::npos);
  // bad usage: a clear error and a non-zero exit
  EXPECT_NE(run(kBin + "/obstacles_offline --scans /nonexistent.txt"), 0);
  EXPECT_NE(run(kBin + "/obstacles_offline"), 0);
}

TEST(Offline, Bag) {
  fs::create_directories(kTmp);
  const fs::path bagfile = kTmp / "scans.bag", out = kTmp / "bag.json";
  {
    rosbag::Bag bag(bagfile.string(), rosbag::bagmode::Write);
    for (int k = 0; k < 4; ++k) {
      sensor_msgs::LaserScan s;
      s.header.stamp = ros::Time(100 + k);
      s.header.frame_id = "laser";
      s.angle_min = -2.0944f;
      s.angle_increment = 0.0061359f;
      s.angle_max = s.angle_min + 682 * s.angle_increment;
      s.range_min = 0.02f;
      s.range_max = 5.0f;
      for (int i = 0; i < 683; ++i) {
        const double a = s.angle_min + i * s.angle_increment;
        s.ranges.push_back(std::abs(a) < 0.3 ? float(1.5 / std::cos(a)) : INFINITY);  // a box face
      }
      bag.write("/scan", ros::Time(100 + k), s);
    }
  }
  ASSERT_EQ(run(kBin + "/obstacles_offline --bag " + bagfile.string() + " --topic /scan --out " + out.string()), 0);
  const std::string j = slurp(out);
  EXPECT_NE(j.find("\"scans\":4"), std::string::npos);
  EXPECT_NE(j.find("\"obstacles\":4"), std::string::npos) << j.substr(j.size() - 200);
  EXPECT_NE(run(kBin + "/obstacles_offline --bag " + bagfile.string() + " --topic /nothing"), 0);
}

TEST(Offline, RealSickScansFromMrptCommon) {
  const std::string rawlog = "/usr/share/mrpt/datasets/2006-01ENE-21-SENA_Telecom Faculty_one_loop_only.rawlog";
  ASSERT_TRUE(fs::exists(rawlog)) << "mrpt-common is a dependency of the workspace";
  fs::create_directories(kTmp);
  const fs::path txt = kTmp / "sick.txt", out = kTmp / "sick.json";
  ASSERT_EQ(run(kBin + "/rawlog_to_scans '" + rawlog + "' " + txt.string()), 0);
  ASSERT_EQ(run(kBin + "/obstacles_offline --scans " + txt.string() + " --out " + out.string()), 0);
  const std::string j = slurp(out);
  EXPECT_NE(j.find("\"scans\":225"), std::string::npos) << j.substr(j.size() - 200);
  EXPECT_NE(j.find("\"unusable\":0"), std::string::npos);
  // a real corridor scan has obstacles in it
  const auto pos = j.find("\"obstacles\":", j.find("\"summary\""));
  ASSERT_NE(pos, std::string::npos);
  EXPECT_GT(std::atoi(j.c_str() + pos + 12), 225);
}
