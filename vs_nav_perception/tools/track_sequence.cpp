// track_sequence: detection on the first image of a folder (or given initial corners),
// then ESM tracking through the rest, re-detecting when tracking is lost; writes one CSV
// line per frame: file,status,u0,v0,u1,v1,u2,v2,u3,v3,residual,ms
//   rosrun vs_nav_perception track_sequence --reference REF.png [--region ...] --K fx,fy,cx,cy
//          --images DIR [--init-corners u0,v0,...,u3,v3] [--out OUT.csv]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli.h"
#include "vs_nav_perception/detector.h"
#include "vs_nav_perception/tracker.h"

using namespace vs_nav_perception;
namespace fs = std::filesystem;

namespace {

/// `why` empty: --help (the usage on stdout, exit 0); else the error, the usage, exit 2.
[[noreturn]] void usage(const std::string& why) {
  std::ostream& os = why.empty() ? std::cout : std::cerr;
  if (!why.empty()) os << "track_sequence: " << why << "\n";
  os << "usage: track_sequence --reference REF.png [--region x1,y1,...] --K fx,fy,cx,cy --images DIR\n"
            << "                      [--init-corners u0,v0,...,u3,v3] [--out OUT.csv]\n";
  std::exit(why.empty() ? 0 : 2);
}

std::vector<double> numbers(const std::string& s, std::size_t n, const std::string& what) {
  std::string error;
  const std::vector<double> v = cli::numbers(s, n, what, error);
  if (!error.empty()) usage(error);
  return v;
}


}  // namespace

int main(int argc, char** argv) {
  std::string ref_path, dir, out_path;
  Quad region, init;
  Intrinsics K;
  bool have_K = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") usage("");
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--reference") ref_path = next();
    else if (a == "--images") dir = next();
    else if (a == "--out") out_path = next();
    else if (a == "--region" || a == "--init-corners") {
      const auto v = numbers(next(), 8, a);
      Quad& q = a == "--region" ? region : init;
      for (int k = 0; k < 4; ++k) q.emplace_back(v[2 * k], v[2 * k + 1]);
    } else if (a == "--K") {
      const auto v = numbers(next(), 4, "--K");
      K.fx = v[0], K.fy = v[1], K.cx = v[2], K.cy = v[3];
      have_K = true;
    } else usage("unknown argument '" + a + "'");
  }
  if (ref_path.empty() || dir.empty() || !have_K) usage("--reference, --images and --K are required");
  const cv::Mat ref = cv::imread(ref_path, cv::IMREAD_COLOR);
  if (ref.empty()) usage("cannot read the reference image '" + ref_path + "'");
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const auto ext = e.path().extension().string();
    if (ext == ".png" || ext == ".jpg" || ext == ".pgm" || ext == ".ppm" || ext == ".jpeg") files.push_back(e.path());
  }
  if (ec) usage("cannot list '" + dir + "'");
  if (files.empty()) usage("no images in '" + dir + "'");
  std::sort(files.begin(), files.end());
  std::ofstream file;
  if (!out_path.empty()) {
    file.open(out_path);
    if (!file) usage("cannot write '" + out_path + "'");
  }
  std::ostream& os = out_path.empty() ? std::cout : file;
  os << "file,status,u0,v0,u1,v1,u2,v2,u3,v3,residual,ms\n";
  try {
    LandmarkDetector det(ref, region, DetectorParams{});
    PlanarTracker tracker(TrackerParams{});
    int tracked = 0, detected = 0;
    for (std::size_t k = 0; k < files.size(); ++k) {
      const cv::Mat img = cv::imread(files[k].string(), cv::IMREAD_COLOR);
      const cv::Mat gray = toGray(img);
      if (gray.empty()) {
        os << files[k].filename().string() << ",unreadable,,,,,,,,,,\n";
        continue;
      }
      K.width = gray.cols;
      K.height = gray.rows;
      std::string status;
      Quad corners;
      double residual = 0, ms = 0;
      if (tracker.initialised()) {
        const TrackResult r = tracker.track(gray);
        if (r.ok) status = "tracked", corners = r.corners, residual = r.residual, ms = r.ms, ++tracked;
      }
      if (status.empty()) {
        Mat3 G;
        bool have = false;
        if (k == 0 && init.size() == 4) {
          G = homographyFromCorners(det.region(), init);
          have = true;
        } else {
          const Detection d = det.detect(gray, K);
          have = d.found;
          G = d.G;
          ms = d.ms_total;
        }
        if (have && tracker.init(gray, det.region(), G)) {
          status = "detected";
          corners = transfer(G, det.region());
          ++detected;
        } else {
          status = "lost";
        }
      }
      os << files[k].filename().string() << "," << status;
      for (int c = 0; c < 4; ++c)
        if (corners.size() == 4) os << "," << corners[c].x() << "," << corners[c].y();
        else os << ",,";
      os << "," << residual << "," << ms << "\n";
    }
    std::cerr << "track_sequence: " << files.size() << " frames, " << tracked << " tracked, " << detected
              << " (re)detected\n";
  } catch (const std::invalid_argument& e) {
    usage(e.what());
  }
  return 0;
}
