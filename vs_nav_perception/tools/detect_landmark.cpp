// detect_landmark: one detection, printed as JSON (rosrun vs_nav_perception detect_landmark --help).
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "vs_nav_common/cli.h"
#include "vs_nav_perception/detector.h"

using namespace vs_nav_perception;
namespace cli = vs_nav_common::cli;

namespace {

std::string json(const Mat3& M) {
  std::ostringstream os;
  os.precision(10);
  os << '[';
  for (int i = 0; i < 9; ++i) os << (i ? "," : "") << M(i / 3, i % 3);
  return os.str() + "]";
}

}  // namespace

int main(int argc, char** argv) {
  std::string ref_path, img_path, region_text, K_text, method = "2pt";
  DetectorParams params;
  cli::Command cmd("detect_landmark", "--reference REF.png [--region x1,y1,...,x4,y4] --image IMG.png --K fx,fy,cx,cy [options]",
                   "One detection of the reference's poster in the image, printed as JSON (exit 0 found, 1 not found).");
  cmd.add()("reference", cli::po::value(&ref_path)->required(), "the goal's reference image")
      ("region", cli::po::value(&region_text), "the poster's corners in the reference, TL TR BR BL, px (default: the whole image)")
      ("image", cli::po::value(&img_path)->required(), "the image to search")
      ("K", cli::po::value(&K_text)->required(), "the camera's fx,fy,cx,cy, px")
      ("method", cli::po::value(&method)->default_value(method), "2pt (constrained) or 4pt")
      ("iterations", cli::po::value(&params.ransac.max_iterations)->default_value(params.ransac.max_iterations), "RANSAC hypotheses")
      ("threshold", cli::po::value(&params.ransac.threshold)->default_value(params.ransac.threshold), "inlier transfer error, px")
      ("features", cli::po::value(&params.max_features)->default_value(params.max_features), "keypoints per image")
      ("ratio", cli::po::value(&params.ratio)->default_value(params.ratio), "Lowe's ratio test")
      ("feature", cli::po::value(&params.feature)->default_value(params.feature), "sift, orb, brisk, akaze, kaze or mser_sift");
  cmd.parse(argc, argv);
  Quad region;
  if (!region_text.empty()) {
    const auto v = cli::numbers(cmd, region_text, 8, "--region");
    for (int k = 0; k < 4; ++k) region.emplace_back(v[2 * k], v[2 * k + 1]);
  }
  Intrinsics K;
  const auto k = cli::numbers(cmd, K_text, 4, "--K");
  K.fx = k[0], K.fy = k[1], K.cx = k[2], K.cy = k[3];
  bool ok;
  params.ransac.method = parseMethod(method, &ok);
  if (!ok) cmd.fail("--method is 2pt or 4pt");
  const cv::Mat ref = cv::imread(ref_path, cv::IMREAD_COLOR), img = cv::imread(img_path, cv::IMREAD_COLOR);
  if (ref.empty()) cmd.fail("cannot read the reference image '" + ref_path + "'");
  if (img.empty()) cmd.fail("cannot read the image '" + img_path + "'");
  K.width = img.cols;
  K.height = img.rows;
  const std::string kerr = validate(K);
  if (!kerr.empty()) cmd.fail("--K: " + kerr);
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
    cmd.fail(e.what());
  }
}
