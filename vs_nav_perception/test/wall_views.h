// Posters vs_nav was never tuned on, for tests and `./vsnav bench perception`: natural
// images from Debian's opencv-doc, each hung on a wall of clutter (other pictures of
// opencv-doc's), seen by the robot's camera under planar motion 1-6 m from the goal (the
// camera at the poster's height, turning about its vertical axis), with the true corners.
// The negative views are the same wall with the poster taken down. Images are not shipped:
// they come from /usr/share/doc/opencv-doc/examples/data at run time.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "vs_nav_perception/camera.h"
#include "vs_nav_perception/homography.h"

namespace vs_nav_perception::testing {

/// The opencv-doc examples folder.
const std::string& openCvDocData();

/// A poster of the view set: an opencv-doc image, a kind, and how it is altered.
struct NaturalPoster {
  std::string name;   ///< short name
  std::string file;   ///< in openCvDocData()
  std::string kind;   ///< what makes it hard
  double contrast = 1.0;  ///< grey levels scaled about their mean (low contrast < 1)
};

/// The view set's posters: large smooth areas, fine repetitive texture, low contrast, and a
/// busy natural picture.
std::vector<NaturalPoster> naturalPosters();

/// A robot pose relative to the goal, in the goal's frame (x towards the wall, y left, yaw
/// counter-clockwise), m and rad.
struct ViewPose {
  double x = 0, y = 0, yaw = 0;
};

struct WallView {
  cv::Mat image;     ///< grey, the camera's size
  Quad truth;        ///< the poster's corners (TL TR BR BL), px
  ViewPose pose;
  double width_px = 0;  ///< the poster's top edge in the image
};

/// A wall (a vertical plane) with clutter and, unless `with_poster` is false, the poster
/// hung `goal_distance` m in front of the goal, its centre at the camera's height.
class WallScene {
 public:
  /// Throws std::runtime_error naming a missing opencv-doc file.
  WallScene(const NaturalPoster& poster, double poster_width_m, double goal_distance, bool with_poster,
            unsigned clutter_seed);

  const Intrinsics& K() const { return K_; }
  double goalDistance() const { return goal_distance_; }
  /// The camera image from `p`, with the lighting changed (gain, offset), blur sigma (px)
  /// and noise (grey levels); `truth` the poster's corners (also without the poster).
  WallView view(const ViewPose& p, double gain = 1.0, double offset = 0.0, double blur = 0.0, double noise = 0.0,
                unsigned seed = 0) const;
  /// The goal's image: the reference and its region.
  WallView reference() const { return view(ViewPose{}); }

 private:
  /// One picture on the wall: its pyramid (full resolution first, each level half the
  /// last), px per metre at full resolution, and the wall point (goal frame: y left, z up,
  /// m) of its pixel (0, 0).
  struct Layer {
    std::vector<cv::Mat> pyramid;
    double px_per_m = 0;
    double y0 = 0, z0 = 0;
  };
  /// layer px (at pyramid level `level`) -> image px for the camera at p
  cv::Matx33d homography(const Layer& layer, int level, const ViewPose& p) const;
  /// `layer` drawn into `image` from p (the level that suits the view's scale)
  void draw(const Layer& layer, const ViewPose& p, cv::Mat& image) const;

  Intrinsics K_;
  double goal_distance_ = 0;
  Layer wall_;    ///< the clutter
  Layer poster_;  ///< empty pyramid without the poster
  Quad poster_corners_;  ///< the poster's outer corners, wall points (y, z), TL TR BR BL
};

/// Views from poses 1-6 m behind and beside the goal (x from -5.5 to -0.3, |y| up to 1.5 m),
/// the poster wholly in view and at least `min_width_px` wide, looking at it within the view;
/// lighting, blur and noise vary. Deterministic in `seed`.
std::vector<WallView> wallViews(const WallScene& scene, int n, double min_width_px, unsigned seed);

/// The mean corner distance between two quads, px.
double quadError(const Quad& a, const Quad& b);

}  // namespace vs_nav_perception::testing
