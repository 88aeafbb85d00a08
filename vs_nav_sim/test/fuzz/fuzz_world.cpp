// libFuzzer target over the world and scenario file parsers (world.h, scenario.h): arbitrary
// text must parse or be refused with a WorldError, nothing else (no other exception, no
// sanitizer report). Built with clang by tools/run_fuzz.sh; seeded with small worlds and
// scenarios (test/fuzz/seeds) whose images are a tiny PNG written at start.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "vs_nav_sim/scenario.h"
#include "vs_nav_sim/world.h"

namespace {
std::string base_dir;  // where relative image paths resolve: holds tiny.png
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  base_dir = (std::filesystem::temp_directory_path() / ("vs_nav_fuzz_world_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(base_dir);
  cv::Mat tiny(16, 16, CV_8UC3, cv::Scalar(40, 120, 200));
  cv::imwrite(base_dir + "/tiny.png", tiny);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  // the first byte: world (even) or scenario (odd); the rest is the file's text
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (data[0] & 1) {
      const vs_nav_sim::Scenario s = vs_nav_sim::parseScenario(text, base_dir + "/fuzz_scenario.yaml");
      if (s.runs < 1 || !(s.timeout_s > 0) || !std::isfinite(s.start.x) || !std::isfinite(s.goal.theta) ||
          !std::isfinite(s.start_dx))
        __builtin_trap();  // accepted what its checks refuse
    } else {
      const vs_nav_sim::World w = vs_nav_sim::parseWorld(text, "fuzz_world.yaml", base_dir);
      for (const auto& p : w.posters)
        if (!(p.width > 0) || !(p.height > 0) || p.image_bgr.empty() || !p.center.allFinite()) __builtin_trap();
    }
  } catch (const vs_nav_sim::WorldError&) {
  }
  return 0;
}
