#include "conversions.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include <opencv2/imgproc.hpp>

namespace vs_nav_perception {

sensor_msgs::Image toImageMsg(const cv::Mat& image, const std_msgs::Header& h) {
  const cv::Mat c = image.isContinuous() ? image : image.clone();
  sensor_msgs::Image img;
  img.header = h;
  img.height = static_cast<uint32_t>(c.rows);
  img.width = static_cast<uint32_t>(c.cols);
  img.encoding = c.channels() == 1 ? "mono8" : "bgr8";
  img.step = static_cast<uint32_t>(c.cols * c.channels());
  img.data.assign(c.data, c.data + c.total() * c.elemSize());
  return img;
}

CameraCalibration toCalibration(const sensor_msgs::CameraInfo& ci) {
  CameraCalibration c;
  c.width = static_cast<int>(ci.width);
  c.height = static_cast<int>(ci.height);
  c.distortion_model = ci.distortion_model;
  c.D = ci.D;
  std::copy(ci.K.begin(), ci.K.end(), c.K.begin());
  std::copy(ci.R.begin(), ci.R.end(), c.R.begin());
  std::copy(ci.P.begin(), ci.P.end(), c.P.begin());
  return c;
}

namespace {
template <std::size_t N>
void put(boost::array<double, N>& a, const Mat3& M) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[3 * i + j] = M(i, j);
}
template <std::size_t N>
void put(boost::array<double, N>& a, const std::vector<Vec2>& q) {
  for (std::size_t k = 0; k < 4 && k < q.size(); ++k) {
    a[2 * k] = q[k].x();
    a[2 * k + 1] = q[k].y();
  }
}
}  // namespace

vs_nav_msgs::Detection toMsg(const Detection& d, const Quad& region, const std_msgs::Header& h, const std::string& method,
                             const std::optional<Vec2>& poster_size) {
  vs_nav_msgs::Detection m;
  m.header = h;
  m.found = d.found;
  m.reason = d.reason;
  m.method = method;
  put(m.G, d.G);
  put(m.H_N, d.H_N);
  put(m.corners, d.corners);
  put(m.reference_region, region);
  m.keypoints = static_cast<uint32_t>(d.keypoints);
  m.matches = static_cast<uint32_t>(d.matches);
  m.inliers = static_cast<uint32_t>(d.inliers);
  m.hypotheses = static_cast<uint32_t>(d.hypotheses);
  m.ncc = d.ncc;
  m.verified = d.verified;
  m.ms_features = d.ms_features;
  m.ms_matching = d.ms_matching;
  m.ms_ransac = d.ms_ransac;
  m.ms_total = d.ms_total;
  if (poster_size) m.poster_size = {poster_size->x(), poster_size->y()};
  return m;
}

Detection fromMsg(const vs_nav_msgs::Detection& m, Quad* region, std::optional<Vec2>* poster_size) {
  Detection d;
  d.found = m.found;
  d.reason = m.reason;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      d.G(i, j) = m.G[3 * i + j];
      d.H_N(i, j) = m.H_N[3 * i + j];
    }
  for (int k = 0; k < 4; ++k) d.corners.emplace_back(m.corners[2 * k], m.corners[2 * k + 1]);
  if (region) {
    region->clear();
    for (int k = 0; k < 4; ++k) region->emplace_back(m.reference_region[2 * k], m.reference_region[2 * k + 1]);
  }
  d.inliers = static_cast<int>(m.inliers);
  d.matches = static_cast<int>(m.matches);
  if (poster_size) {
    poster_size->reset();
    if (m.poster_size[0] > 0 || m.poster_size[1] > 0) *poster_size = Vec2(m.poster_size[0], m.poster_size[1]);
  }
  return d;
}

vs_nav_msgs::Target toMsg(const TargetOutput& o, const std_msgs::Header& h) {
  vs_nav_msgs::Target m;
  m.header = h;
  m.status = static_cast<uint8_t>(o.status);
  m.reason = o.reason;
  put(m.G, o.G);
  put(m.H_N, o.H_N);
  put(m.corners, o.corners);
  put(m.corners_normalized, o.corners_normalized);
  m.plane_known = o.plane_known;
  if (o.plane_known) {
    m.plane_normal.x = o.plane.n.x();
    m.plane_normal.y = o.plane.n.y();
    m.plane_normal.z = o.plane.n.z();
    m.plane_distance = o.plane.d;
  }
  m.quality = o.quality;
  m.time_since_seen = o.time_since_seen;
  m.position_sigma = o.position_sigma;
  m.bearing_sigma = o.bearing_sigma;
  if (o.poster) m.poster_size = {o.poster->width(), o.poster->height()};
  m.size_source = toString(o.size_source);
  m.scale_sigma = o.scale_sigma;
  if (o.last_detection_stamp > 0) m.last_detection.fromSec(o.last_detection_stamp);
  return m;
}

Pose3 toPose3(const geometry_msgs::Pose& p) {
  Pose3 T = Pose3::Identity();
  T.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  T.linear() = Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z)
                   .normalized()
                   .toRotationMatrix();
  return T;
}

cv::Mat overlay(const cv::Mat& image, const TargetOutput& o) {
  cv::Mat out;
  if (image.channels() == 1) cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  else out = image.clone();
  if (o.corners.size() == 4) {
    const cv::Scalar colour = o.status == TargetStatus::kTracking ? cv::Scalar(0, 220, 0) : cv::Scalar(0, 140, 255);
    for (int k = 0; k < 4; ++k) {
      const cv::Point a(int(std::lround(o.corners[k].x())), int(std::lround(o.corners[k].y())));
      const cv::Point b(int(std::lround(o.corners[(k + 1) % 4].x())), int(std::lround(o.corners[(k + 1) % 4].y())));
      cv::line(out, a, b, colour, 2, cv::LINE_AA);
      cv::circle(out, a, 4, colour, -1, cv::LINE_AA);
    }
  }
  char text[160];
  std::snprintf(text, sizeof text, "%s", toString(o.status));
  if (o.bearing_sigma >= 0)
    std::snprintf(text, sizeof text, "%s, bearing +/-%.1f deg", toString(o.status), o.bearing_sigma * 180 / M_PI);
  cv::putText(out, text, cv::Point(10, 25), cv::FONT_HERSHEY_SIMPLEX, 0.7,
              o.status == TargetStatus::kTracking ? cv::Scalar(0, 220, 0) : cv::Scalar(0, 140, 255), 2);
  if (o.poster)
    std::snprintf(text, sizeof text, "poster %.2f x %.2f m, %s", o.poster->width(), o.poster->height(),
                  toString(o.size_source));
  else
    std::snprintf(text, sizeof text, "poster size %s", toString(o.size_source));
  cv::putText(out, text, cv::Point(10, 50), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(255, 255, 255), 1);
  return out;
}

}  // namespace vs_nav_perception
