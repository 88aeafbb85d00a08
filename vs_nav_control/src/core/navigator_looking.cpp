// The behaviours that look for the poster (thesis Fig. 3.5): OBJECT_RECOGNITION, standing
// still for the detector; TARGET_REACQUISITION, the heading controller (3.27)-(3.29) turning
// towards the estimate; SEARCH (ours), turning in steps when there is no estimate worth
// turning to. And where the poster is believed to be.
#include <cmath>
#include <limits>

#include "format.h"
#include "vs_nav_control/navigator.h"
#include "vs_nav_control/reacquisition.h"

namespace vs_nav_control {

Command Navigator::stepObjectRecognition(double now, NavigatorOutput& out) {
  out.controller = "none (recognising)";
  if (visible()) transition(now, Behaviour::kGoalDriven, "poster recognised", out);
  else if (now - entered_ > p_.recognition_timeout)
    transition(now, Behaviour::kSearch, "poster not recognised in " + fmt(p_.recognition_timeout, 1) + " s", out);
  return Command{};
}

Command Navigator::stepTargetReacquisition(double now, const Pose2D& robot, NavigatorOutput& out) {
  out.controller = "reacquisition";
  double err = 0;
  const Command c = reacquisition(robot, &err);
  if (!haveCorners() && !target_point_) {
    transition(now, Behaviour::kSearch, "no estimate of the target", out);
  } else if (!estimatePlausible()) {
    transition(now, Behaviour::kSearch, doubtText(), out);
  } else if (err < p_.thr_hc) {
    transition(now, Behaviour::kObjectRecognition, "heading aligned (|x_mc| = " + fmt(err, 3) + ")", out);
  } else if (now - entered_ > p_.reacquisition_timeout) {
    transition(now, Behaviour::kSearch, "re-acquisition took longer than " + fmt(p_.reacquisition_timeout, 0) + " s", out);
  } else {
    return c;
  }
  return Command{};
}

Command Navigator::stepSearch(double now, const Pose2D& robot, NavigatorOutput& out) {
  out.controller = "search";
  search_.turnedTo(robot.theta);
  if (visible()) {
    transition(now, Behaviour::kGoalDriven, "poster found while searching", out);
    return Command{};
  }
  if (search_.exhausted()) {
    transition(now, Behaviour::kFailed, "poster not found after turning " + fmt(search_.turned() * 180 / M_PI, 0) + " deg",
               out);
    return Command{};
  }
  const double none = -std::numeric_limits<double>::infinity();
  return search_.command(now, target_ ? target_->last_detection : none);
}

void Navigator::rememberTarget(const Pose2D& robot) {
  Vec2 c = Vec2::Zero();
  for (const auto& q : target_->corners) c += q / 4.0;
  double Z = p_.servo.z_bar;
  if (target_->plane) {
    const double den = target_->plane->n.dot(Vec3(c.x(), c.y(), 1.0));
    if (den > 1e-6) Z = target_->plane->d / den;
  }
  target_point_ = cameraPose(robot, p_.mount) * (Z * Vec3(c.x(), c.y(), 1.0));
}

double Navigator::targetBearing(const Pose2D& r) const {
  if (!target_point_ && leg_) return std::atan2(leg_->y - r.y, leg_->x - r.x);  // on the leg: its end
  if (!target_point_) return r.theta;
  return std::atan2(target_point_->y() - r.y, target_point_->x() - r.x);
}

Command Navigator::reacquisition(const Pose2D& robot, double* error) const {
  Command c;
  if (haveCorners()) {
    // (3.28)-(3.29) on the estimated corners, (3.27) turning towards them
    *error = std::abs(massCentreX(target_->corners));
    c.w = reacquisitionOmega(target_->corners, p_.lambda_h);
  } else if (target_point_) {
    // no corners (the estimate is behind the camera): the remembered direction
    const double e = wrapAngle(targetBearing(robot) - robot.theta);
    *error = std::abs(e) < M_PI / 2 ? std::abs(std::tan(e)) : 1e9;
    c.w = p_.lambda_h * e;
  } else {
    *error = 1e9;
  }
  return c;
}

std::string Navigator::doubtText() const {
  return "the estimate is too uncertain to turn to (bearing sigma " +
         fmt((target_ ? target_->bearing_sigma : -1.0) * 180 / M_PI, 0) + " deg > " +
         fmt(p_.reacquisition_max_sigma * 180 / M_PI, 0) + ")";
}

bool Navigator::estimatePlausible() const {
  return !target_ || visible() || target_->bearing_sigma < 0 || target_->bearing_sigma <= p_.reacquisition_max_sigma;
}

}  // namespace vs_nav_control
