#include "vs_nav_control/goal_session.h"

#include <cmath>
#include <sstream>

#include "vs_nav_common/reference_format.h"

namespace vs_nav_control {

const char* toString(GoalOutcome o) {
  switch (o) {
    case GoalOutcome::kGoalReached: return "GOAL_REACHED";
    case GoalOutcome::kFailed: return "FAILED";
    case GoalOutcome::kPreempted: return "PREEMPTED";
  }
  return "?";
}

std::string validate(const GoalRequest& g) {
  std::ostringstream os;
  if (g.image_width < 64 || g.image_height < 48)
    os << "the reference image is " << g.image_width << "x" << g.image_height << " px: too small (at least 64x48); ";
  const std::string region = g.image_width >= 64 && g.image_height >= 48
                                 ? vs_nav_common::checkRegionInImage(g.region, g.image_width, g.image_height)
                                 : vs_nav_common::checkReferenceRegion(g.region);
  for (const std::string& why : {region, vs_nav_common::checkPosterSize(g.poster_size)})
    if (!why.empty()) os << why << "; ";
  if (!(g.position_tolerance >= 0 && g.position_tolerance <= 0.5)) os << "position_tolerance must be in [0, 0.5] m; ";
  if (!(g.heading_tolerance >= 0 && g.heading_tolerance <= 0.5)) os << "heading_tolerance must be in [0, 0.5] rad; ";
  return os.str();
}

NavigatorParams paramsForGoal(const NavigatorParams& defaults, const GoalRequest& g) {
  NavigatorParams p = defaults;
  if (g.position_tolerance > 0) p.positioning_params.position_tolerance = g.position_tolerance;
  if (g.heading_tolerance > 0) p.positioning_params.heading_tolerance = g.heading_tolerance;
  return p;
}

GoalSession::GoalSession(double reference_timeout) : timeout_(reference_timeout) {}

GoalError goalError(const std::optional<Pose2D>& robot_in_goal) {
  if (!robot_in_goal) return {};
  return GoalError{std::hypot(robot_in_goal->x, robot_in_goal->y), robot_in_goal->theta};
}

bool GoalSession::feedbackDue(double now) {
  const double period = state_ == State::kActive ? 0.2 : state_ == State::kWaitingForReference ? 0.5 : -1.0;
  if (period < 0 || (now >= last_feedback_ && now - last_feedback_ < period)) return false;
  last_feedback_ = now;
  return true;
}

std::uint32_t GoalSession::begin(double now, std::optional<GoalEnd>* preempted) {
  if (state_ != State::kIdle) {
    if (preempted) *preempted = GoalEnd{GoalOutcome::kPreempted, "preempted by a new goal"};
    stop_owed_ = stop_owed_ || state_ == State::kActive;
  }
  pending_end_.reset();
  awaiting_ = false;
  state_ = State::kWaitingForReference;
  sent_at_ = now;
  return ++id_;
}

void GoalSession::startLaunchReference(double now) {
  state_ = State::kActive;
  active_since_ = now;
}

std::uint32_t GoalSession::nextReference(double now) {
  if (state_ == State::kActive) {
    awaiting_ = true;
    sent_at_ = now;
  }
  return ++id_;
}

void GoalSession::onReferenceStatus(std::uint32_t id, bool accepted, const std::string& reason, double now) {
  if (id != id_) return;
  if (state_ == State::kActive && awaiting_) {
    awaiting_ = false;
    if (!accepted) fail("the detector refused the reference: " + reason);
    return;
  }
  if (state_ != State::kWaitingForReference) return;
  if (accepted) {
    state_ = State::kActive;
    active_since_ = now;
  } else {
    state_ = State::kIdle;
    pending_end_ = GoalEnd{GoalOutcome::kFailed, "the detector refused the reference: " + reason};
  }
}

bool GoalSession::awaitPrerequisite(double now, double max_wait, const std::string& what, const std::string& why) {
  if (state_ != State::kActive) return false;
  if (now - active_since_ <= max_wait) return true;
  std::ostringstream os;
  os << what << " is unknown after " << std::lround(max_wait) << " s: " << why;
  fail(os.str());
  return false;
}

void GoalSession::cancel(const std::string& why) {
  if (state_ == State::kIdle) return;
  stop_owed_ = stop_owed_ || state_ == State::kActive;
  state_ = State::kIdle;
  awaiting_ = false;
  pending_end_ = GoalEnd{GoalOutcome::kPreempted, why};
}

void GoalSession::fail(const std::string& why) {
  if (state_ == State::kIdle) return;
  stop_owed_ = stop_owed_ || state_ == State::kActive;
  state_ = State::kIdle;
  awaiting_ = false;
  pending_end_ = GoalEnd{GoalOutcome::kFailed, why};
}

GoalSession::Cycle GoalSession::cycle(double now, std::optional<Behaviour> behaviour, const std::string& failure) {
  Cycle c;
  if (state_ == State::kWaitingForReference && now - sent_at_ > timeout_) {
    state_ = State::kIdle;
    std::ostringstream os;
    os << "the detector did not answer on the reference within " << timeout_ << " s (is it running?)";
    pending_end_ = GoalEnd{GoalOutcome::kFailed, os.str()};
  }
  if (state_ == State::kActive && awaiting_ && now - sent_at_ > timeout_) {
    std::ostringstream os;
    os << "the detector did not answer on the next waypoint's reference within " << timeout_ << " s";
    fail(os.str());
  }
  if (state_ == State::kActive && behaviour &&
      (*behaviour == Behaviour::kGoalReached || *behaviour == Behaviour::kFailed)) {
    // the navigator's command this cycle was zero: its last
    pending_end_ = GoalEnd{*behaviour == Behaviour::kGoalReached ? GoalOutcome::kGoalReached : GoalOutcome::kFailed,
                           *behaviour == Behaviour::kGoalReached ? "goal reached" : failure};
    state_ = State::kIdle;
  }
  c.ended = pending_end_;
  pending_end_.reset();
  c.publish_stop = stop_owed_;
  stop_owed_ = false;
  return c;
}

}  // namespace vs_nav_control
