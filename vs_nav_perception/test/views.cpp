#include "views.h"

#include <opencv2/imgproc.hpp>

namespace vs_nav_perception::testing {

PosterScene::PosterScene(const std::string& world_file, int poster) : poster_(poster) {
  world_ = vs_nav_sim::loadWorld(world_file);
  geometry_ = vs_nav_sim::buildGeometry(world_);
  renderer_ = std::make_unique<vs_nav_sim::SceneRenderer>(geometry_);
  physics_ = std::make_unique<vs_nav_sim::PhysicsWorld>(geometry_, world_.robot.radius, world_.robot.height);
  K_ = sim_K_;
}

cv::Mat PosterScene::render(double x, double y, double yaw) {
  return renderer_->render(sim_K_, vs_nav_sim::opticalInWorld({x, y, yaw}, mount_));
}

Pose3 PosterScene::cameraPose(double x, double y, double yaw) const {
  return vs_nav_sim::opticalInWorld({x, y, yaw}, mount_);
}

bool PosterScene::corners(double x, double y, double yaw, Quad& out) const {
  const auto& p = world_.posters[poster_];
  const Eigen::Vector3d r(-std::sin(p.yaw), std::cos(p.yaw), 0.0), up(0, 0, 1);
  const double hw = p.width / 2, hh = p.height / 2;
  const Eigen::Vector3d c[4] = {p.center - hw * r + hh * up, p.center + hw * r + hh * up,
                                p.center + hw * r - hh * up, p.center - hw * r - hh * up};
  out.clear();
  const auto T = cameraPose(x, y, yaw);
  for (const auto& q : c) {
    const auto m = vs_nav_sim::project(sim_K_, T, q);
    if (!m) return false;
    out.push_back(*m);
  }
  return true;
}

bool PosterScene::occluded(double x, double y, double yaw) const {
  const auto& p = world_.posters[poster_];
  const Eigen::Vector3d r(-std::sin(p.yaw), std::cos(p.yaw), 0.0), up(0, 0, 1);
  const Eigen::Vector3d cam = cameraPose(x, y, yaw).translation();
  for (double sr : {-0.5, 0.5})
    for (double su : {-0.5, 0.5}) {
      const Eigen::Vector3d corner = p.center + sr * p.width * r + su * p.height * up;
      const Eigen::Vector3d d = corner - cam;
      // the poster hangs a few mm in front of its wall: stop the ray 5 cm short of it
      if (physics_->castRay(cam, d.normalized(), d.norm() - 0.05) < d.norm() - 0.05) return true;
    }
  return false;
}

Plane PosterScene::planeInMap() const {
  const auto& p = world_.posters[poster_];
  Plane pl;
  pl.n = -Eigen::Vector3d(std::cos(p.yaw), std::sin(p.yaw), 0.0);  // from the viewer towards the poster
  pl.d = pl.n.dot(p.center);
  return pl;
}

Mat3 constrainedG(const Intrinsics& K, double yaw, double tx, double tz, const Plane& plane_in_ref) {
  // the camera moved by T_ref_cur = (Ry(yaw), (tx, 0, tz)); points map with T_cur_ref
  Pose3 T_ref_cur = Pose3::Identity();
  T_ref_cur.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitY()).toRotationMatrix();
  T_ref_cur.translation() = Vec3(tx, 0, tz);
  const Mat3 H = planarHomography(T_ref_cur.inverse(), plane_in_ref);
  Mat3 G = K.K() * H * K.Kinv();
  return G / G(2, 2);
}

cv::Mat warpView(const cv::Mat& reference, const Mat3& G, double blur_sigma, double noise, unsigned seed) {
  cv::Mat Gm(3, 3, CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Gm.at<double>(i, j) = G(i, j);
  cv::Mat out;
  cv::warpPerspective(reference, out, Gm, reference.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                      cv::Scalar::all(90));
  if (blur_sigma > 0) cv::GaussianBlur(out, out, cv::Size(0, 0), blur_sigma);
  if (noise > 0) {
    cv::RNG rng(seed);
    cv::Mat n(out.size(), CV_MAKETYPE(CV_16S, out.channels()));
    rng.fill(n, cv::RNG::NORMAL, 0, noise);
    cv::Mat o;
    cv::add(out, n, o, cv::noArray(), out.type());
    out = o;
  }
  return out;
}

double cornerError(const Mat3& G, const Mat3& G_true, const Quad& region) {
  double e = 0;
  for (const auto& c : region) e += (transfer(G, c) - transfer(G_true, c)).norm();
  return e / double(region.size());
}

}  // namespace vs_nav_perception::testing
