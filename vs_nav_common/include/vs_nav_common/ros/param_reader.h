// The one reader of private parameters for every nodelet and the simulator node: typed,
// optionally range-checked, a missing parameter keeps its default, and every problem is
// collected with the parameter's name so that a node reports them all at once (one FATAL)
// instead of stopping at the first. Header-only (roscpp).
//
// Rules, the same everywhere: a number is an int or a double, finite; an integer is an int
// or a double with an integral value (3.0, not 3.5); a flag is a bool; a list is an array of
// numbers ([] = unset, the empty list).
#pragma once

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <ros/node_handle.h>

namespace vs_nav_common {

/// A closed interval a value must lie in (either end may be open to infinity).
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  static Range atLeast(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
  static Range between(double lo, double hi) { return {lo, hi}; }
  bool contains(double v) const { return v >= min && v <= max; }
};

class ParamReader {
 public:
  explicit ParamReader(const ros::NodeHandle& nh) : nh_(nh) {}

  // In place: `v` holds the default and keeps it when the parameter is not set or is bad.
  void read(const std::string& name, double& v, const Range& r = {}) {
    XmlRpc::XmlRpcValue x;
    if (!fetch(name, x)) return;
    double d;
    if (!asNumber(x, d) || !std::isfinite(d)) return bad(name, "must be a finite number");
    if (!r.contains(d)) return outOfRange(name, d, r);
    v = d;
  }
  void read(const std::string& name, int& v, const Range& r = {}) {
    XmlRpc::XmlRpcValue x;
    if (!fetch(name, x)) return;
    double d;
    if (!asNumber(x, d) || d != std::floor(d) || std::abs(d) > std::numeric_limits<int>::max())
      return bad(name, "must be an integer");
    if (!r.contains(d)) return outOfRange(name, d, r);
    v = static_cast<int>(d);
  }
  void read(const std::string& name, bool& v) {
    XmlRpc::XmlRpcValue x;
    if (!fetch(name, x)) return;
    if (x.getType() != XmlRpc::XmlRpcValue::TypeBoolean) return bad(name, "must be true or false");
    v = static_cast<bool>(x);
  }
  void read(const std::string& name, std::string& v) {
    XmlRpc::XmlRpcValue x;
    if (!fetch(name, x)) return;
    if (x.getType() != XmlRpc::XmlRpcValue::TypeString) return bad(name, "must be a string");
    v = static_cast<std::string>(x);
  }
  /// `size` 0: any length; else the list must have exactly `size` numbers (or be []).
  void read(const std::string& name, std::vector<double>& v, std::size_t size = 0) {
    XmlRpc::XmlRpcValue x;
    if (!fetch(name, x)) return;
    if (x.getType() != XmlRpc::XmlRpcValue::TypeArray) return bad(name, "must be a list of numbers");
    if (x.size() == 0) {
      v.clear();  // [] = unset
      return;
    }
    if (size && static_cast<std::size_t>(x.size()) != size)
      return bad(name, "must be a list of " + std::to_string(size) + " numbers");
    std::vector<double> out;
    for (int i = 0; i < x.size(); ++i) {
      double d;
      if (!asNumber(x[i], d) || !std::isfinite(d)) return bad(name + "[" + std::to_string(i) + "]", "must be a finite number");
      out.push_back(d);
    }
    v = out;
  }

  // Returning: the parameter's value, or `def`.
  double num(const std::string& name, double def, const Range& r = {}) { return (read(name, def, r), def); }
  int integer(const std::string& name, int def, const Range& r = {}) { return (read(name, def, r), def); }
  bool flag(const std::string& name, bool def) { return (read(name, def), def); }
  std::string text(const std::string& name, const std::string& def) {
    std::string s = def;
    read(name, s);
    return s;
  }
  std::vector<double> list(const std::string& name, std::size_t size, std::vector<double> def) {
    read(name, def, size);
    return def;
  }

  /// A problem found by the caller (an unknown enum value, a cross-parameter rule).
  void error(const std::string& e) { errors_ << e << "; "; }
  /// Every problem so far, "" when none.
  std::string errors() const { return errors_.str(); }

 private:
  bool fetch(const std::string& name, XmlRpc::XmlRpcValue& x) { return nh_.hasParam(name) && nh_.getParam(name, x); }
  static bool asNumber(const XmlRpc::XmlRpcValue& x, double& d) {
    auto& v = const_cast<XmlRpc::XmlRpcValue&>(x);  // XmlRpc's conversions are not const
    if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) d = static_cast<double>(v);
    else if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) d = static_cast<int>(v);
    else return false;
    return true;
  }
  void bad(const std::string& name, const std::string& what) { errors_ << "~" << name << " " << what << "; "; }
  void outOfRange(const std::string& name, double d, const Range& r) {
    errors_ << "~" << name << " must be ";
    if (std::isinf(r.max)) errors_ << ">= " << r.min;
    else if (std::isinf(r.min)) errors_ << "<= " << r.max;
    else errors_ << "in [" << r.min << ", " << r.max << "]";
    errors_ << " (got " << d << "); ";
  }

  ros::NodeHandle nh_;
  std::ostringstream errors_;
};

}  // namespace vs_nav_common
