#include "wall_views.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace vs_nav_perception::testing {
namespace {

constexpr double kWallPxPerM = 300;      // the clutter's resolution
constexpr double kWallWidth = 18, kWallHeight = 7;  // m, centred straight ahead of the goal

cv::Mat load(const std::string& file) {
  cv::Mat m = cv::imread(openCvDocData() + file, cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw std::runtime_error("opencv-doc's " + file + " is missing (Debian package opencv-doc)");
  return m;
}

std::vector<cv::Mat> pyramidOf(const cv::Mat& image) {
  std::vector<cv::Mat> p{image};
  while (std::min(p.back().cols, p.back().rows) > 16) {
    cv::Mat half;
    cv::pyrDown(p.back(), half);
    p.push_back(half);
  }
  return p;
}

/// opencv-doc's pictures that hang beside the poster (none of them a poster of the set)
const std::vector<std::string>& clutterFiles() {
  static const std::vector<std::string> f{"baboon.jpg",  "fruits.jpg", "pic1.png",    "pic3.png",   "pic5.png",
                                          "aero1.jpg",   "leuvenA.jpg", "blox.jpg",   "box_in_scene.png",
                                          "graf1.png",   "basketball1.png", "chicky_512.png", "smarties.png",
                                          "messi5.jpg",  "notes.png",   "stuff.jpg", "left01.jpg", "board.jpg"};
  return f;
}

}  // namespace

const std::string& openCvDocData() {
  static const std::string d = "/usr/share/doc/opencv-doc/examples/data/";
  return d;
}

std::vector<NaturalPoster> naturalPosters() {
  return {
      {"apple", "apple.jpg", "large smooth areas (a fruit on a plain ground)", 1.0},
      {"building", "building.jpg", "fine repetitive texture (rows of windows)", 1.0},
      {"home_low_contrast", "home.jpg", "low contrast (grey levels x 0.35)", 0.35},
      {"butterfly", "butterfly.jpg", "a busy natural picture", 1.0},
      {"orange", "orange.jpg", "large smooth areas (one fruit, most of it plain)", 1.0},
      {"suzanne", "Blender_Suzanne1.jpg", "smooth shading, few corners (a rendered head)", 1.0},
  };
}

WallScene::WallScene(const NaturalPoster& poster, double poster_width_m, double goal_distance, bool with_poster,
                     unsigned clutter_seed)
    : goal_distance_(goal_distance) {
  K_ = Intrinsics::centred(554, 640, 480);

  cv::Mat p = load(poster.file);
  if (poster.contrast != 1.0) {
    const double mean = cv::mean(p)[0];
    p.convertTo(p, CV_8U, poster.contrast, mean * (1 - poster.contrast));
  }
  const double pw = poster_width_m, ph = poster_width_m * p.rows / p.cols;
  poster_corners_ = {Vec2(pw / 2, ph / 2), Vec2(-pw / 2, ph / 2), Vec2(-pw / 2, -ph / 2), Vec2(pw / 2, -ph / 2)};

  // the wall: a plaster of low-frequency noise, pictures hung on it away from the poster
  std::mt19937 rng(clutter_seed);
  const int W = int(kWallWidth * kWallPxPerM), H = int(kWallHeight * kWallPxPerM);
  cv::Mat coarse(H / 40 + 1, W / 40 + 1, CV_32F);
  cv::RNG(clutter_seed).fill(coarse, cv::RNG::NORMAL, 150, 18);
  cv::Mat wall;
  cv::resize(coarse, wall, cv::Size(W, H), 0, 0, cv::INTER_CUBIC);
  wall.convertTo(wall, CV_8U);
  const auto& files = clutterFiles();
  std::uniform_real_distribution<double> U(0, 1);
  const cv::Rect2d keep_clear(W / 2.0 - (pw / 2 + 0.15) * kWallPxPerM, H / 2.0 - (ph / 2 + 0.15) * kWallPxPerM,
                              (pw + 0.3) * kWallPxPerM, (ph + 0.3) * kWallPxPerM);
  std::vector<cv::Rect> hung;
  for (int k = 0, tries = 0; k < 70 && tries < 3000; ++tries) {
    const cv::Mat pic = load(files[k % files.size()]);
    const double w = (0.3 + 0.9 * U(rng)) * kWallPxPerM, h = w * pic.rows / pic.cols;
    const cv::Rect r(int(U(rng) * (W - w)), int(U(rng) * (H - h)), int(w), int(h));
    if ((cv::Rect2d(r) & keep_clear).area() > 0) continue;
    bool overlaps = false;
    for (const auto& o : hung) overlaps = overlaps || (r & o).area() > 0.2 * std::min(r.area(), o.area());
    if (overlaps) continue;
    cv::Mat fitted;
    cv::resize(pic, fitted, r.size(), 0, 0, cv::INTER_AREA);
    fitted.copyTo(wall(r));
    hung.push_back(r);
    ++k;
  }
  wall_.pyramid = pyramidOf(wall);
  wall_.px_per_m = kWallPxPerM;
  wall_.y0 = kWallWidth / 2;
  wall_.z0 = kWallHeight / 2;
  if (with_poster) {
    poster_.pyramid = pyramidOf(p);
    poster_.px_per_m = p.cols / pw;
    poster_.y0 = pw / 2 - 0.5 / poster_.px_per_m;  // pixel (0, 0)'s centre, half a pixel in
    poster_.z0 = ph / 2 - 0.5 / poster_.px_per_m;
  }
}

cv::Matx33d WallScene::homography(const Layer& layer, int level, const ViewPose& p) const {
  // a layer pixel (u, v) at full resolution is the wall point (D, y0 - u/s, z0 - v/s) in the
  // goal frame; the camera at (x, y) looks along yaw, optical x right, y down
  const double s = layer.px_per_m, t = std::ldexp(1.0, level);  // level px -> full px
  const cv::Matx33d A(0, 0, goal_distance_ - p.x,  //
                      -t / s, 0, layer.y0 - p.y,    //
                      0, -t / s, layer.z0);
  const double c = std::cos(p.yaw), sn = std::sin(p.yaw);
  const cv::Matx33d Rt(sn, -c, 0,  // optical x = (sin, -cos, 0)
                       0, 0, -1,   // optical y = down
                       c, sn, 0);  // optical z = the heading
  const cv::Matx33d K(K_.fx, 0, K_.cx, 0, K_.fy, K_.cy, 0, 0, 1);
  // pixel centres: level pixel i covers full-resolution [t i - 0.5 .. t (i + 1) - 0.5]
  const cv::Matx33d centre(1, 0, (t - 1) / (2 * t), 0, 1, (t - 1) / (2 * t), 0, 0, 1);
  return K * Rt * A * centre;
}

void WallScene::draw(const Layer& layer, const ViewPose& p, cv::Mat& image) const {
  // image px per layer px where the camera looks: the level that keeps it in (0.5, 1]
  const double dist = std::max(0.3, (goal_distance_ - p.x) / std::max(0.2, std::cos(p.yaw)));
  const double m = K_.fx / (dist * layer.px_per_m);
  int level = m >= 1 ? 0 : int(std::floor(std::log2(1 / m)));
  level = std::clamp(level, 0, int(layer.pyramid.size()) - 1);
  const cv::Mat& src = layer.pyramid[level];
  const cv::Mat H(homography(layer, level, p));
  cv::Mat warped, mask;
  cv::warpPerspective(src, warped, H, image.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::warpPerspective(cv::Mat(src.size(), CV_32F, cv::Scalar(1.0)), mask, H, image.size(), cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat w, im;
  warped.convertTo(w, CV_32F);
  image.convertTo(im, CV_32F);
  im = im.mul(1.0 - mask) + w.mul(mask);
  im.convertTo(image, CV_8U);
}

WallView WallScene::view(const ViewPose& p, double gain, double offset, double blur, double noise,
                         unsigned seed) const {
  WallView v;
  v.pose = p;
  v.image = cv::Mat(K_.height, K_.width, CV_8U, cv::Scalar(60));  // the floor and ceiling beyond the wall
  draw(wall_, p, v.image);
  if (!poster_.pyramid.empty()) draw(poster_, p, v.image);
  if (gain != 1.0 || offset != 0.0) v.image.convertTo(v.image, CV_8U, gain, offset);
  if (blur > 0) cv::GaussianBlur(v.image, v.image, cv::Size(0, 0), blur);
  if (noise > 0) {
    cv::Mat n(v.image.size(), CV_16S);
    cv::RNG(seed).fill(n, cv::RNG::NORMAL, 0, noise);
    cv::Mat o;
    cv::add(v.image, n, o, cv::noArray(), CV_8U);
    v.image = o;
  }
  // the corners: wall points through the same camera
  Layer unit;
  unit.px_per_m = 1;
  const cv::Matx33d H = homography(unit, 0, p);
  for (const auto& c : poster_corners_) {
    const cv::Vec3d q = H * cv::Vec3d(unit.y0 - c.x(), unit.z0 - c.y(), 1);
    v.truth.emplace_back(q[0] / q[2], q[1] / q[2]);
  }
  v.width_px = (v.truth[1] - v.truth[0]).norm();
  return v;
}

std::vector<WallView> wallViews(const WallScene& scene, int n, double min_width_px, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> R(1.0, 6.0), Phi(-1.2, 1.2), Look(-0.35, 0.35), Gain(0.7, 1.3),
      Off(-20, 20), Blur(0.0, 1.0);
  std::vector<WallView> out;
  for (int tries = 0; int(out.size()) < n && tries < 100 * n; ++tries) {
    const double r = R(rng), phi = Phi(rng);
    ViewPose p{-r * std::cos(phi), r * std::sin(phi), 0};
    const double D = scene.goalDistance();
    if (p.x > D - 0.9) continue;  // closer than 0.9 m to the wall
    // looking at the poster, off by up to 20 degrees
    p.yaw = std::atan2(-p.y, D - p.x) + Look(rng);
    const double gain = Gain(rng), offset = Off(rng), blur = Blur(rng);
    WallView v = scene.view(p, gain, offset, blur, 2.0, seed + tries);
    bool inside = v.width_px >= min_width_px;
    for (const auto& c : v.truth)
      inside = inside && c.x() >= 0 && c.y() >= 0 && c.x() <= scene.K().width - 1 && c.y() <= scene.K().height - 1;
    if (inside) out.push_back(std::move(v));
  }
  return out;
}

double quadError(const Quad& a, const Quad& b) {
  double e = 0;
  for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) e += (a[k] - b[k]).norm();
  return a.empty() ? 0.0 : e / double(a.size());
}

}  // namespace vs_nav_perception::testing
