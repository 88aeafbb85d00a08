// GOAL_REACHED by the image (an addition to the thesis): the positioning's "at the goal",
// by its pose, counts only when an image taken standing still there agrees.
#include "format.h"
#include "vs_nav_control/navigator.h"

namespace vs_nav_control {

std::optional<double> Navigator::imageError() const {
  if (!visible() || !servo_) return std::nullopt;
  const VisualState s = visualState(Pose2D{});
  if (s.x.empty()) return std::nullopt;
  return servo_->error(s);
}

bool Navigator::confirmGoal(double now, const std::string& pose_text, NavigatorOutput& out) {
  // the image that confirms is one taken standing still at the goal: one taken before the
  // stop shows where the robot was, not where it stopped
  if (stopped_at_ < 0) stopped_at_ = now;
  const bool still = target_ && target_->stamp >= stopped_at_ + p_.reached_settle;
  const auto e = still ? imageError() : std::nullopt;
  if (!e) {
    // stand still and look; the image must confirm the goal
    if (reached_waiting_since_ < 0) reached_waiting_since_ = now;
    out.request_detection = !visible();
    out.goal_check = "at the goal by the pose (" + pose_text + "), " +
                     (visible() ? std::string("stopped, waiting for an image taken still")
                                : std::string("waiting for the poster to be tracked"));
    if (now - reached_waiting_since_ > p_.reached_wait)
      transition(now, Behaviour::kObjectRecognition,
                 "at the goal by the pose (" + pose_text + ") but the poster is not in view for " +
                     fmt(p_.reached_wait, 1) + " s: the image cannot confirm it",
                 out);
    return true;
  }
  reached_waiting_since_ = -1.0;
  out.feature_error = *e;
  if (*e < p_.reached_feature_tolerance) {
    transition(now, Behaviour::kGoalReached,
               "at the goal: " + pose_text + ", feature error " + fmt(*e, 4) +
                   (positioning_.settled() ? " (settled: lateral error below the manoeuvres' reach)" : ""),
               out);
    return true;
  }
  // the pose says "there", the image does not: not a success; the positioning starts again
  // from the pose the image gives now
  out.goal_check = "the pose says at the goal (" + pose_text + ") but the feature error is " + fmt(*e, 4) + " > " +
                   fmt(p_.reached_feature_tolerance, 4);
  if (++reached_refusals_ > p_.reached_max_refusals) {
    transition(now, Behaviour::kFailed, out.goal_check + ", " + std::to_string(reached_refusals_) + " times", out);
    return true;
  }
  positioning_active_ = false;
  positioning_.reset();
  stopped_at_ = -1.0;
  return false;
}

}  // namespace vs_nav_control
