// /diagnostics of one nodelet (diagnostic_updater): each input's rate and age, and the
// node's own state. Wiring only: the figures are InputStats'.
#pragma once

#include <cstdio>
#include <functional>
#include <map>
#include <mutex>
#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include "vs_nav_common/input_stats.h"

namespace vs_nav_common {

class NodeHealth {
 public:
  using Status = diagnostic_updater::DiagnosticStatusWrapper;
  using StateFn = std::function<void(Status&)>;

  /// `name`: the nodelet's (getName()), which prefixes its statuses. Publishes once a second.
  NodeHealth(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& name) : updater_(nh, pnh, name) {
    updater_.setHardwareID("vs_nav");
    updater_.add("inputs", [this](Status& s) { inputs(s); });
    timer_ = nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent&) { updater_.force_update(); });
  }
  /// Stopping the timer waits for a publication in progress: nothing here is used after.
  ~NodeHealth() { timer_.stop(); }
  NodeHealth(const NodeHealth&) = delete;
  NodeHealth& operator=(const NodeHealth&) = delete;

  /// An input to watch: WARN when none came for `max_age` s (<= 0: irregular, never stale)
  /// or none ever came.
  void addInput(const std::string& input, double max_age) {
    std::lock_guard<std::mutex> lock(mutex_);
    inputs_.emplace(input, Input{InputStats(2.0), max_age});
  }

  /// A message of `input` arrived (any thread).
  void tick(const std::string& input) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = inputs_.find(input);
    if (it != inputs_.end()) it->second.stats.arrived(ros::Time::now().toSec());
  }

  /// The node's own status, filled at each publication (from the timer's thread: lock what
  /// it reads).
  void setState(const StateFn& state) { updater_.add("state", state); }

 private:
  struct Input {
    InputStats stats;
    double max_age;
  };

  void inputs(Status& s) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double now = ros::Time::now().toSec();
    std::string stale, never;
    for (const auto& [name, in] : inputs_) {
      const double age = in.stats.age(now);
      char v[96];
      if (age < 0) {
        never += (never.empty() ? "" : ", ") + name;
        std::snprintf(v, sizeof v, "none yet");
      } else {
        if (in.max_age > 0 && age > in.max_age) stale += (stale.empty() ? "" : ", ") + name;
        std::snprintf(v, sizeof v, "%.1f Hz, last %.2f s ago", in.stats.rate(now), age);
      }
      s.add(name, v);
    }
    if (!stale.empty()) s.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "stale: %s", stale.c_str());
    else if (!never.empty()) s.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "none yet: %s", never.c_str());
    else s.summary(diagnostic_msgs::DiagnosticStatus::OK, "all inputs arriving");
  }

  diagnostic_updater::Updater updater_;
  std::mutex mutex_;
  std::map<std::string, Input> inputs_;
  ros::Timer timer_;  ///< last: stopped (destroyed) before what it uses
};

}  // namespace vs_nav_common
