// SEARCH, looking for a poster that is nowhere in view (an addition to Fig. 3.5): a turn
// in place in steps, each followed by a pause that lasts until a detection has looked at a
// frame taken standing still, whatever the detector's speed; bounded by max_angle. No ROS.
#pragma once

#include <cmath>
#include <string>

#include "vs_nav_control/types.h"

namespace vs_nav_control {

struct SearchParams {
  double speed = 0.4;           ///< rad/s
  double step = 0.6;            ///< rad turned between pauses (< 2 half_fov: every heading is seen)
  double settle = 0.25;         ///< s after a step before a frame counts as taken still
  double pause = 1.5;           ///< s at most still after each step, waiting for a detection on a still frame
  double max_angle = 2 * M_PI;  ///< rad: a search turning more fails
};

std::string validate(const SearchParams& p);

class Search {
 public:
  explicit Search(const SearchParams& p) : p_(p) {}

  /// Begins at `now`, heading `theta`, with a pause (the heading it starts from is looked
  /// at still too); the turns go left (`direction` +1) or right (-1).
  void start(double now, double theta, double direction);
  /// The robot's heading now: what it turned since the last call counts, either way.
  void turnedTo(double theta);
  /// This cycle's command: still while pausing, until a detection has looked at a frame
  /// stamped settle s after the pause began (`last_detection`: the newest detection's frame
  /// stamp, -inf none) or for pause s; else the turn, until a step is done.
  Command command(double now, double last_detection);

  double turned() const { return turned_; }
  /// It turned more than max_angle.
  bool exhausted() const { return turned_ > p_.max_angle; }

 private:
  SearchParams p_;
  double turned_ = 0.0, phase_start_ = 0.0, last_theta_ = 0.0, step_turned_ = 0.0;
  bool pausing_ = false;
  double direction_ = 1.0;
};

}  // namespace vs_nav_control
