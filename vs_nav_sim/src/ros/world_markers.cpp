#include "world_markers.h"

#include <cmath>

#include "sim_conversions.h"

namespace vs_nav_sim {

visualization_msgs::MarkerArray worldMarkers(const World& w) {
  visualization_msgs::MarkerArray arr;
  int id = 0;
  auto base = [&](const std::string& ns, int type) {
    visualization_msgs::Marker m;
    m.header.frame_id = "map";
    m.ns = ns;
    m.id = id++;
    m.type = type;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1;
    m.color.a = 1.0;
    return m;
  };
  for (const auto& wall : w.walls) {
    auto m = base("walls", visualization_msgs::Marker::CUBE);
    const Eigen::Vector2d d = wall.to - wall.from, c = (wall.from + wall.to) / 2;
    m.pose.position.x = c.x();
    m.pose.position.y = c.y();
    m.pose.position.z = wall.height / 2;
    m.pose.orientation = yawQuat(std::atan2(d.y(), d.x()));
    m.scale.x = d.norm();
    m.scale.y = wall.thickness;
    m.scale.z = wall.height;
    m.color.r = wall.surface.color.r;
    m.color.g = wall.surface.color.g;
    m.color.b = wall.surface.color.b;
    m.color.a = 0.5;
    arr.markers.push_back(m);
  }
  for (const auto& o : w.obstacles) {
    auto m = base("obstacles", o.type == ObstacleType::Box ? visualization_msgs::Marker::CUBE
                                                            : visualization_msgs::Marker::CYLINDER);
    m.pose.position.x = o.center.x();
    m.pose.position.y = o.center.y();
    const double h = o.type == ObstacleType::Box ? o.size.z() : o.height;
    m.pose.position.z = h / 2;
    m.pose.orientation = yawQuat(o.yaw);
    m.scale.x = o.type == ObstacleType::Box ? o.size.x() : 2 * o.radius;
    m.scale.y = o.type == ObstacleType::Box ? o.size.y() : 2 * o.radius;
    m.scale.z = h;
    m.color.r = o.color.r;
    m.color.g = o.color.g;
    m.color.b = o.color.b;
    arr.markers.push_back(m);
  }
  for (const auto& p : w.posters) {
    auto m = base("posters", visualization_msgs::Marker::CUBE);
    m.pose.position.x = p.center.x();
    m.pose.position.y = p.center.y();
    m.pose.position.z = p.center.z();
    m.pose.orientation = yawQuat(p.yaw);
    m.scale.x = 0.01;
    m.scale.y = p.width;
    m.scale.z = p.height;
    m.color.r = 0.9;
    m.color.g = 0.8;
    m.color.b = 0.1;
    arr.markers.push_back(m);
  }
  {
    auto m = base("robot", visualization_msgs::Marker::CYLINDER);
    m.header.frame_id = "base_link";
    m.pose.position.z = 0.05;
    m.scale.x = m.scale.y = 2 * w.robot.radius;
    m.scale.z = 0.1;
    m.color.r = 0.2;
    m.color.g = 0.4;
    m.color.b = 0.9;
    m.color.a = 0.6;
    m.frame_locked = true;
    arr.markers.push_back(m);
  }
  return arr;
}

}  // namespace vs_nav_sim
