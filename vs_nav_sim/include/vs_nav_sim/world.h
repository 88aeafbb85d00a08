// World description of the simulator: walls, posters, obstacles, robot start.
// Parsed from YAML (documented field by field in vs_nav_sim/README.md). No ROS.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "vs_nav_sim/types.h"

namespace vs_nav_sim {

/// Thrown for any problem in a world file; what() names the file and the field.
class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Surface look: flat colour, or a texture ("noise" = procedural, seeded; else an image path).
struct Surface {
  Color color;
  std::string texture;        ///< "" (none), "noise", or an image file (resolved path)
  double texture_size = 1.0;  ///< metres covered by one repeat of the texture
  cv::Mat texture_image;      ///< loaded image (BGR) when texture is a file
};

struct Wall {
  Eigen::Vector2d from{0, 0}, to{1, 0};  ///< m, map frame
  double height = 2.5;                   ///< m
  double thickness = 0.1;                ///< m, centred on the from-to line
  Surface surface;
};

struct Poster {
  std::string image;               ///< resolved path
  cv::Mat image_bgr;               ///< loaded image
  Eigen::Vector3d center{0, 0, 1}; ///< m, map frame
  double yaw = 0.0;                ///< rad, direction the printed face looks towards
  double width = 0.558;            ///< m
  double height = 0.735;           ///< m
};

enum class ObstacleType { Box, Cylinder };

struct Obstacle {
  ObstacleType type = ObstacleType::Box;
  Eigen::Vector2d center{0, 0};       ///< m, map frame
  Eigen::Vector3d size{0.5, 0.5, 0.5};///< box: sx, sy, sz in m
  double radius = 0.2;                ///< cylinder, m
  double height = 0.8;                ///< cylinder, m
  double yaw = 0.0;                   ///< rad (box)
  Color color{0.8, 0.5, 0.2};
};

struct RobotSpec {
  Pose2D start;          ///< map frame; yaw given in degrees in the file
  double radius = 0.25;  ///< m, collision disc
  double height = 1.0;   ///< m, collision cylinder height (from the floor)
};

struct World {
  std::string name;
  std::uint64_t seed = 0;
  std::string file;  ///< where it was read from ("" if parsed from text)
  std::vector<Wall> walls;
  std::vector<Poster> posters;
  std::vector<Obstacle> obstacles;
  RobotSpec robot;
  Surface floor;
  Color background{0.80, 0.82, 0.85};  ///< what the camera sees where nothing is (ceiling/sky)
};

/// Reads and validates a world file. Relative paths inside are relative to the file.
World loadWorld(const std::string& path);

/// Parses world YAML text. `origin` names the source in error messages; relative image
/// paths are resolved against `base_dir`.
World parseWorld(const std::string& yaml_text, const std::string& origin, const std::string& base_dir);

}  // namespace vs_nav_sim
