// detect_landmark: one detection, printed as JSON.
//   rosrun vs_nav_perception detect_landmark --reference REF.png [--region x1,y1,...,x4,y4]
//          --image IMG.png --K fx,fy,cx,cy [--method 2pt|4pt] [--iterations N]
//          [--threshold PX] [--features N] [--ratio R] [--feature sift|orb|brisk|akaze|kaze|mser_sift]
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "cli.h"
#include "vs_nav_perception/detector.h"

using namespace vs_nav_perception;

namespace {

/// `why` empty: --help (the usage on stdout, exit 0); else the error, the usage, exit 2.
[[noreturn]] void usage(const std::string& why) {
  std::ostream& os = why.empty() ? std::cout : std::cerr;
  if (!why.empty()) os << "detect_landmark: " << why << "\n";
  os << "usage: detect_landmark --reference REF.png [--region x1,y1,...,x4,y4] --image IMG.png\n"
            << "                       --K fx,fy,cx,cy [--method 2pt|4pt] [--iterations N] [--threshold PX]\n"
            << "                       [--features N] [--ratio R] [--feature sift|orb|brisk|akaze|kaze|mser_sift]\n";
  std::exit(why.empty() ? 0 : 2);
}

std::vector<double> numbers(const std::string& s, std::size_t n, const std::string& what) {
  std::string error;
  const std::vector<double> v = cli::numbers(s, n, what, error);
  if (!error.empty()) usage(error);
  return v;
}

std::string json(const Mat3& M) {
  std::ostringstream os;
  os.precision(10);
  os << '[';
  for (int i = 0; i < 9; ++i) os << (i ? "," : "") << M(i / 3, i % 3);
  return os.str() + "]";
}

}  // namespace

int main(int argc, char** argv) {
  std::string ref_path, img_path;
  Quad region;
  Intrinsics K;
  bool have_K = false;
  DetectorParams params;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") usage("");
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--reference") ref_path = next();
    else if (a == "--image") img_path = next();
    else if (a == "--region") {
      const auto v = numbers(next(), 8, "--region");
      for (int k = 0; k < 4; ++k) region.emplace_back(v[2 * k], v[2 * k + 1]);
    } else if (a == "--K") {
      const auto v = numbers(next(), 4, "--K");
      K.fx = v[0], K.fy = v[1], K.cx = v[2], K.cy = v[3];
      have_K = true;
    } else if (a == "--method") {
      bool ok;
      params.ransac.method = parseMethod(next(), &ok);
      if (!ok) usage("--method is 2pt or 4pt");
    } else if (a == "--iterations") params.ransac.max_iterations = std::atoi(next().c_str());
    else if (a == "--threshold") params.ransac.threshold = std::atof(next().c_str());
    else if (a == "--features") params.max_features = std::atoi(next().c_str());
    else if (a == "--ratio") params.ratio = std::atof(next().c_str());
    else if (a == "--feature") params.feature = next();
    else usage("unknown argument '" + a + "'");
  }
  if (ref_path.empty() || img_path.empty() || !have_K) usage("--reference, --image and --K are required");
  const cv::Mat ref = cv::imread(ref_path, cv::IMREAD_COLOR), img = cv::imread(img_path, cv::IMREAD_COLOR);
  if (ref.empty()) usage("cannot read the reference image '" + ref_path + "'");
  if (img.empty()) usage("cannot read the image '" + img_path + "'");
  K.width = img.cols;
  K.height = img.rows;
  const std::string kerr = validate(K);
  if (!kerr.empty()) usage("--K: " + kerr);
  try {
    const LandmarkDetector det(ref, region, params);
    const Detection d = det.detect(img, K);
    std::printf("{\"found\":%s,\"reason\":\"%s\",\"G\":%s,\"H_N\":%s,\"corners\":[", d.found ? "true" : "false",
                d.reason.c_str(), json(d.G).c_str(), json(d.H_N).c_str());
    for (std::size_t k = 0; k < d.corners.size(); ++k)
      std::printf("%s[%.3f,%.3f]", k ? "," : "", d.corners[k].x(), d.corners[k].y());
    std::printf("],\"keypoints\":%d,\"matches\":%d,\"inliers\":%d,\"hypotheses\":%d,\"ncc\":%.3f,\"verified\":%s,"
                "\"refined\":%s,\"refine_shift\":%.3f,\"at_half_resolution\":%s,"
                "\"ms\":{\"features\":%.2f,\"matching\":%.2f,\"ransac\":%.2f,\"refine\":%.2f,\"total\":%.2f}}\n",
                d.keypoints, d.matches, d.inliers, d.hypotheses, d.ncc, d.verified ? "true" : "false",
                d.refined ? "true" : "false", d.refine_shift, d.at_half_resolution ? "true" : "false", d.ms_features, d.ms_matching, d.ms_ransac, d.ms_refine,
                d.ms_total);
    return d.found ? 0 : 1;
  } catch (const std::invalid_argument& e) {
    usage(e.what());
  }
}
