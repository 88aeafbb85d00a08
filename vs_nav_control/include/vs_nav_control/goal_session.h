// The life of a goal sent through the action (NavigateToReference): idle without one, the
// detector's answer on its reference awaited, the navigation, the end. It decides what the
// Navigator nodelet publishes — no cmd_vel at all while idle (teleoperation and other nodes
// are never overridden), one zero command when a goal ends — and what the action's result
// says. No ROS.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vs_nav_control/navigator.h"

namespace vs_nav_control {

enum class GoalOutcome { kGoalReached = 0, kFailed = 1, kPreempted = 2 };
const char* toString(GoalOutcome o);

/// What a goal asks besides its image; refused goals get the reason.
struct GoalRequest {
  int image_width = 0, image_height = 0;  ///< px of the reference photograph
  std::vector<double> region;             ///< px, 8 numbers or empty (the whole image)
  std::vector<double> poster_size;        ///< m, 2 numbers or empty (not given)
  double position_tolerance = 0.0;        ///< m, 0: the navigator's
  double heading_tolerance = 0.0;         ///< rad, 0: the navigator's
};

/// Empty when `g` can be sent to the detector, else why not (the action's FAILED reason).
std::string validate(const GoalRequest& g);

/// The navigator's parameters for goal `g` (its tolerances replace the defaults when given).
NavigatorParams paramsForGoal(const NavigatorParams& defaults, const GoalRequest& g);

/// How far the goal still is, as the action's feedback and result say it: from the
/// navigator's estimate of the robot in the goal frame (distance m, -1 unknown; heading rad).
struct GoalError {
  double distance = -1.0;
  double heading = 0.0;
};
GoalError goalError(const std::optional<Pose2D>& robot_in_goal);

struct GoalEnd {
  GoalOutcome outcome = GoalOutcome::kFailed;
  std::string reason;
};

class GoalSession {
 public:
  enum class State { kIdle, kWaitingForReference, kActive };

  /// `reference_timeout`: s to wait for the detector's answer on a goal's reference
  explicit GoalSession(double reference_timeout = 15.0);

  /// A goal accepted by the action server at `now`: its id (1, 2, ...), sent to the
  /// detector with the reference. A goal running is preempted (`preempted` is its end).
  std::uint32_t begin(double now, std::optional<GoalEnd>* preempted = nullptr);
  /// No action: the launch's reference (goal 0) is driven to at once (the simulator's path).
  void startLaunchReference(double now);
  /// A route's next waypoint: a new id for its reference, sent to the detector while the
  /// goal stays active (the navigator drives on meanwhile); the detector's answer is awaited
  /// as begin's is (a refusal or no answer within the timeout ends the goal FAILED).
  std::uint32_t nextReference(double now);
  /// A route's waypoint reference is with the detector but not yet answered.
  bool awaitingReference() const { return awaiting_; }
  /// The detector's answer for goal `id` (answers for other goals are ignored).
  /// Refused: the goal ends FAILED with the detector's reason.
  void onReferenceStatus(std::uint32_t id, bool accepted, const std::string& reason, double now);
  /// The goal is cancelled (or preempted without a new one): it ends PREEMPTED.
  void cancel(const std::string& why);
  /// The goal cannot go on (a prerequisite is missing): it ends FAILED with `why`.
  void fail(const std::string& why);

  /// The goal is active but the navigator cannot be made yet: `what` (e.g. "the camera's
  /// mounting") is unknown, `why` says what is missing. True while the goal waits for it,
  /// standing; once the goal has been active `max_wait` s it ends FAILED naming both (false).
  bool awaitPrerequisite(double now, double max_wait, const std::string& what, const std::string& why);

  /// The navigator runs (is updated, its command published) only while this holds.
  bool active() const { return state_ == State::kActive; }

  struct Cycle {
    bool publish_stop = false;     ///< publish one zero command now (a running goal was cancelled or preempted)
    std::optional<GoalEnd> ended;  ///< the goal ended: the action's result
  };
  /// After each control cycle at `now` (and at once after begin / cancel / an answer);
  /// `behaviour` / `failure`: the navigator's output when it ran this cycle.
  Cycle cycle(double now, std::optional<Behaviour> behaviour = std::nullopt, const std::string& failure = "");

  /// The action's feedback is due at `now`: 5 Hz while driving, 2 Hz while the detector's
  /// answer is awaited, never while idle.
  bool feedbackDue(double now);

  State state() const { return state_; }
  std::uint32_t goalId() const { return id_; }
  /// s since the goal was accepted (the detector answering) — 0 while idle
  double elapsed(double now) const { return state_ == State::kActive ? now - active_since_ : 0.0; }

 private:
  double timeout_;
  State state_ = State::kIdle;
  std::uint32_t id_ = 0;
  double sent_at_ = 0.0, active_since_ = 0.0;
  std::optional<GoalEnd> pending_end_;  ///< ended between cycles (refused, cancelled)
  bool stop_owed_ = false;              ///< a zero command is owed to the base
  bool awaiting_ = false;               ///< nextReference's answer not yet in
  double last_feedback_ = -1e9;
};

}  // namespace vs_nav_control
