#include "vs_nav_sim/faults.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace vs_nav_sim {

namespace {

const char* const kSensors[] = {"camera", "stereo", "laser", "odom"};

double number(const std::string& text, const std::string& what, const std::string& whole) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
    throw std::invalid_argument("fault '" + whole + "': " + what + " must be a number, got '" + text + "'");
  return v;
}

}  // namespace

const char* toString(FaultKind k) {
  switch (k) {
    case FaultKind::kSilent: return "silent";
    case FaultKind::kDrop: return "drop";
    case FaultKind::kDelay: return "delay";
    case FaultKind::kOutliers: return "outliers";
    case FaultKind::kJump: return "jump";
    case FaultKind::kFreeze: return "freeze";
    case FaultKind::kResize: return "resize";
  }
  return "?";
}

Fault parseFault(const std::string& text) {
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("fault '" + text + "': " + why +
                                 " (SENSOR[:KIND[=VALUE]][@START][+DURATION], vs_nav_sim/README.md, \"Faults\")");
  };
  Fault f;
  std::string head = text, when, duration;
  // +DURATION last (after @START, or after the kind when there is no START)
  if (const auto plus = text.find('+', text.find('@') == std::string::npos ? 0 : text.find('@'));
      plus != std::string::npos) {
    duration = text.substr(plus + 1);
    head = text.substr(0, plus);
  }
  if (const auto at = head.find('@'); at != std::string::npos) {
    when = head.substr(at + 1);
    head = head.substr(0, at);
  }
  std::string kind = "silent", value;
  if (const auto colon = head.find(':'); colon != std::string::npos) {
    kind = head.substr(colon + 1);
    head = head.substr(0, colon);
    if (const auto eq = kind.find('='); eq != std::string::npos) {
      value = kind.substr(eq + 1);
      kind = kind.substr(0, eq);
    }
  }
  f.sensor = head;
  bool known = false;
  for (const char* s : kSensors) known = known || f.sensor == s;
  if (!known) throw bad("unknown sensor '" + f.sensor + "' (camera, stereo, laser, odom)");
  if (!duration.empty() || (!text.empty() && text.back() == '+')) {
    f.duration = number(duration, "DURATION", text);
    if (!(f.duration > 0)) throw bad("DURATION must be > 0 s");
  }
  if (!when.empty()) f.start = number(when, "START", text);
  if (!(f.start >= 0)) throw bad("START must be >= 0 s");
  // which kinds take a value, in what range, on which sensors
  struct Spec {
    const char* name;
    FaultKind kind;
    bool needs_value;
    double lo, hi;
    const char* sensors;
  };
  static const Spec specs[] = {
      {"silent", FaultKind::kSilent, false, 0, 0, "camera stereo laser odom"},
      {"drop", FaultKind::kDrop, true, 0, 1, "camera stereo laser odom"},
      {"delay", FaultKind::kDelay, true, 0, 5, "camera stereo laser odom"},
      {"outliers", FaultKind::kOutliers, true, 0, 1, "laser"},
      {"jump", FaultKind::kJump, false, 0, 0, "odom"},
      {"freeze", FaultKind::kFreeze, false, 0, 0, "odom"},
      {"resize", FaultKind::kResize, true, 0.1, 10, "camera"},
  };
  const Spec* spec = nullptr;
  for (const auto& s : specs)
    if (kind == s.name) spec = &s;
  if (!spec) throw bad("unknown kind '" + kind + "' (silent, drop, delay, outliers, jump, freeze, resize)");
  if ((" " + std::string(spec->sensors) + " ").find(" " + f.sensor + " ") == std::string::npos)
    throw bad(kind + " is for " + spec->sensors + " only");
  f.kind = spec->kind;
  if (spec->needs_value) {
    if (value.empty()) throw bad(kind + " needs =VALUE");
    f.value = number(value, "VALUE", text);
    if (!(f.value >= spec->lo && f.value <= spec->hi) || (f.kind == FaultKind::kDelay && f.value <= 0)) {
      std::ostringstream range;
      range << kind << "'s VALUE must be in " << (f.kind == FaultKind::kDelay ? "(" : "[") << spec->lo << ", "
            << spec->hi << "]";
      throw bad(range.str());
    }
  } else if (!value.empty()) {
    throw bad(kind + " takes no VALUE");
  }
  return f;
}

std::string toString(const Fault& f) {
  std::ostringstream os;
  os << f.sensor << ":" << toString(f.kind);
  if (f.kind == FaultKind::kDrop || f.kind == FaultKind::kDelay || f.kind == FaultKind::kOutliers ||
      f.kind == FaultKind::kResize)
    os << "=" << f.value;
  os << "@" << f.start;
  if (std::isfinite(f.duration)) os << "+" << f.duration;
  return os.str();
}

bool FaultSchedule::dropped(const std::string& sensor, double t) {
  for (const auto& f : faults_) {
    if (f.sensor != sensor || !f.activeAt(t)) continue;
    if (f.kind == FaultKind::kSilent) return true;
    if (f.kind == FaultKind::kDrop && std::uniform_real_distribution<double>(0, 1)(rng_) < f.value) return true;
  }
  return false;
}

double FaultSchedule::delay(const std::string& sensor, double t) const {
  double d = 0.0;
  for (const auto& f : faults_)
    if (f.sensor == sensor && f.kind == FaultKind::kDelay && f.activeAt(t)) d = std::max(d, f.value);
  return d;
}

int FaultSchedule::corruptScan(double t, std::vector<float>& ranges, float range_min, float range_max) {
  double fraction = 0.0;
  for (const auto& f : faults_)
    if (f.sensor == "laser" && f.kind == FaultKind::kOutliers && f.activeAt(t)) fraction = std::max(fraction, f.value);
  if (fraction <= 0 || ranges.empty()) return 0;
  std::uniform_real_distribution<double> pick(0, 1);
  std::uniform_real_distribution<float> range(range_min, range_max);
  int n = 0;
  for (auto& r : ranges)
    if (pick(rng_) < fraction) {
      r = range(rng_);
      ++n;
    }
  return n;
}

Pose2D FaultSchedule::odometry(double t, const Pose2D& odom, Twist2D& twist) {
  if (jumped_.size() != faults_.size()) jumped_.resize(faults_.size(), false);
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const Fault& f = faults_[i];
    if (f.sensor != "odom" || f.kind != FaultKind::kJump || jumped_[i] || t < f.start) continue;
    // a reset of the wheels' odometry: from here on measured from where it was now
    jumped_[i] = true;
    origin_ = have_origin_ ? compose(origin_, odom) : odom;
    have_origin_ = true;
  }
  Pose2D out = have_origin_ ? compose(inverse(origin_), odom) : odom;
  int freezing = -1;
  for (std::size_t i = 0; i < faults_.size(); ++i)
    if (faults_[i].sensor == "odom" && faults_[i].kind == FaultKind::kFreeze && faults_[i].activeAt(t))
      freezing = static_cast<int>(i);
  if (freezing >= 0) {
    if (frozen_by_ != freezing) frozen_ = out;
    frozen_by_ = freezing;
    twist = Twist2D{};
    return frozen_;
  }
  frozen_by_ = -1;
  return out;
}

double FaultSchedule::infoScale(double t) const {
  for (const auto& f : faults_)
    if (f.sensor == "camera" && f.kind == FaultKind::kResize && f.activeAt(t)) return f.value;
  return 1.0;
}

}  // namespace vs_nav_sim
