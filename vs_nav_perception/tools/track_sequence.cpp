// track_sequence: detection on the first image of a folder (or given initial corners), then
// ESM tracking through the rest, re-detecting when lost (rosrun vs_nav_perception track_sequence --help).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <tuple>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/imgcodecs.hpp>

#include "vs_nav_common/cli.h"
#include "vs_nav_perception/detector.h"
#include "vs_nav_perception/tracker.h"

using namespace vs_nav_perception;
namespace fs = std::filesystem;
namespace cli = vs_nav_common::cli;

namespace {

}  // namespace

int main(int argc, char** argv) {
  std::string ref_path, dir, out_path, region_text, init_text, K_text;
  cli::Command cmd("track_sequence", "--reference REF.png [--region x1,y1,...] --K fx,fy,cx,cy --images DIR [options]",
                   "Detection on the first image of a folder (or given initial corners), then ESM tracking through the rest,\n"
                   "re-detecting when tracking is lost; one CSV line per frame: file,status,u0,v0,...,u3,v3,residual,ms.");
  cmd.add()("reference", cli::po::value(&ref_path)->required(), "the goal's reference image")
      ("region", cli::po::value(&region_text), "the poster's corners in the reference, TL TR BR BL, px (default: the whole image)")
      ("K", cli::po::value(&K_text)->required(), "the camera's fx,fy,cx,cy, px")
      ("images", cli::po::value(&dir)->required(), "a folder of images (png, jpg, pgm, ppm), taken in name order")
      ("init-corners", cli::po::value(&init_text), "the poster's corners in the first image, px (instead of detecting it)")
      ("out", cli::po::value(&out_path), "the CSV file (default: stdout)");
  cmd.parse(argc, argv);
  Quad region, init;
  for (auto [text, q, what] : {std::tuple<std::string*, Quad*, const char*>{&region_text, &region, "--region"},
                               std::tuple<std::string*, Quad*, const char*>{&init_text, &init, "--init-corners"}})
    if (!text->empty()) {
      const auto v = cli::numbers(cmd, *text, 8, what);
      for (int k = 0; k < 4; ++k) q->emplace_back(v[2 * k], v[2 * k + 1]);
    }
  Intrinsics K;
  const auto k = cli::numbers(cmd, K_text, 4, "--K");
  K.fx = k[0], K.fy = k[1], K.cx = k[2], K.cy = k[3];
  const cv::Mat ref = cv::imread(ref_path, cv::IMREAD_COLOR);
  if (ref.empty()) cmd.fail("cannot read the reference image '" + ref_path + "'");
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const auto ext = e.path().extension().string();
    if (ext == ".png" || ext == ".jpg" || ext == ".pgm" || ext == ".ppm" || ext == ".jpeg") files.push_back(e.path());
  }
  if (ec) cmd.fail("cannot list '" + dir + "'");
  if (files.empty()) cmd.fail("no images in '" + dir + "'");
  std::sort(files.begin(), files.end());
  std::ofstream file;
  if (!out_path.empty()) {
    file.open(out_path);
    if (!file) cmd.fail("cannot write '" + out_path + "'");
  }
  std::ostream& os = out_path.empty() ? std::cout : file;
  os << "file,status,u0,v0,u1,v1,u2,v2,u3,v3,residual,ms\n";
  try {
    LandmarkDetector det(ref, region, DetectorParams{});
    PlanarTracker tracker(TrackerParams{});
    tracker.setReference(toGray(ref));  // as the loop tracks: anchored to the reference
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
    cmd.fail(e.what());
  }
  return 0;
}
