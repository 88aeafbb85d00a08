#include "conversions.h"

namespace vs_nav_obstacles {
namespace {

geometry_msgs::Point pt(const Vec2& p) {
  geometry_msgs::Point m;
  m.x = p.x();
  m.y = p.y();
  m.z = 0.0;
  return m;
}

void fill(std::vector<geometry_msgs::Point>& out, const Points& in) {
  out.reserve(in.size());
  for (const auto& p : in) out.push_back(pt(p));
}

visualization_msgs::Marker marker(const std_msgs::Header& h, const std::string& ns, int id, int type, double r, double g,
                                  double b, double a, double scale, double lifetime) {
  visualization_msgs::Marker m;
  m.header = h;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = scale;
  m.color.r = static_cast<float>(r);
  m.color.g = static_cast<float>(g);
  m.color.b = static_cast<float>(b);
  m.color.a = static_cast<float>(a);
  m.lifetime = ros::Duration(lifetime);
  return m;
}

}  // namespace

ScanInput toScanInput(const sensor_msgs::LaserScan& s) {
  ScanInput in;
  in.angle_min = s.angle_min;
  in.angle_max = s.angle_max;
  in.angle_increment = s.angle_increment;
  in.range_min = s.range_min;
  in.range_max = s.range_max;
  in.ranges = s.ranges;
  in.intensities = s.intensities.size();
  return in;
}

std::string statusText(ScanStatus s, const std::string& message) {
  switch (s) {
    case ScanStatus::kOk: return "ok";
    case ScanStatus::kEmpty: return "empty scan: " + message;
    case ScanStatus::kBadGeometry: return "bad scan geometry: " + message;
    case ScanStatus::kBadRangeLimits: return "bad range limits: " + message;
    case ScanStatus::kIntensityMismatch: return "bad scan: " + message;
    case ScanStatus::kNoValidReading: return "no valid reading: " + message;
    case ScanStatus::kTooFewReadings: return "too few readings: " + message;
  }
  return message;
}

vs_nav_msgs::ObstacleArray toMsg(const Extraction& ex, const std_msgs::Header& header, int curve_samples) {
  vs_nav_msgs::ObstacleArray out;
  out.header = header;
  out.status = statusText(ex.status, ex.message);
  out.processing_us = ex.times.total;
  for (const auto& o : ex.obstacles) {
    vs_nav_msgs::Obstacle m;
    m.id = static_cast<uint32_t>(o.id);
    fill(m.points, o.points);
    m.first_beam = static_cast<uint32_t>(o.first_beam);
    m.last_beam = static_cast<uint32_t>(o.last_beam);
    fill(m.polygon, o.polygon);
    fill(m.convex_chain, o.convex);
    fill(m.knots, o.spline.vertices());
    fill(m.control_points, o.spline.controlPoints());
    fill(m.curve, o.spline.sample(curve_samples));
    m.closest = pt(o.closest.point);
    m.distance = o.closest.distance;
    m.closest_t = o.closest.t;
    m.free_side = static_cast<int8_t>(o.free_side);
    out.obstacles.push_back(std::move(m));
  }
  return out;
}

visualization_msgs::MarkerArray toMarkers(const Extraction& ex, const std_msgs::Header& header, const MarkerStyle& st) {
  using visualization_msgs::Marker;
  visualization_msgs::MarkerArray arr;
  Marker clear;
  clear.header = header;
  clear.action = Marker::DELETEALL;
  arr.markers.push_back(clear);
  for (const auto& o : ex.obstacles) {
    const int id = o.id;
    auto points = marker(header, "points", id, Marker::POINTS, 0.1, 0.1, 0.1, 1.0, 0.025, st.lifetime);
    fill(points.points, o.points);
    auto poly = marker(header, "polygonal_chain", id, Marker::LINE_STRIP, 1.0, 0.55, 0.0, 0.8, 0.015, st.lifetime);
    fill(poly.points, o.polygon);
    auto convex = marker(header, "convex_chain", id, Marker::LINE_STRIP, 0.9, 0.0, 0.0, 1.0, 0.02, st.lifetime);
    fill(convex.points, o.convex);
    auto spline = marker(header, "bspline", id, Marker::LINE_STRIP, 0.0, 0.8, 0.0, 1.0, 0.03, st.lifetime);
    fill(spline.points, o.spline.sample(st.curve_samples));
    auto xi0 = marker(header, "envelope_xi0", id, Marker::LINE_STRIP, 0.1, 0.3, 1.0, 0.9, 0.012, st.lifetime);
    fill(xi0.points, envelope(o.spline, st.d0, o.free_side, st.curve_samples));
    auto xip = marker(header, "envelope_xi_plus", id, Marker::LINE_STRIP, 0.4, 0.7, 1.0, 0.6, 0.01, st.lifetime);
    fill(xip.points, envelope(o.spline, st.d_plus, o.free_side, st.curve_samples));
    auto text = marker(header, "ids", id, Marker::TEXT_VIEW_FACING, 0.0, 0.0, 0.0, 1.0, 0.18, st.lifetime);
    text.text = std::to_string(id);
    text.pose.position = pt(o.closest.point);
    text.pose.position.z = 0.3;
    for (auto* m : {&points, &poly, &convex, &spline, &xi0, &xip})
      if (m->points.size() >= (m->type == Marker::POINTS ? 1u : 2u)) arr.markers.push_back(*m);
    arr.markers.push_back(text);
  }
  return arr;
}

}  // namespace vs_nav_obstacles
