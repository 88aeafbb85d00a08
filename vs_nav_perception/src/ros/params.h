// Reading private parameters with defaults, collecting type errors by name.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include <ros/node_handle.h>

namespace vs_nav_perception {

class ParamReader {
 public:
  explicit ParamReader(ros::NodeHandle& nh) : nh_(nh) {}
  double num(const std::string& name, double def) {
    if (!nh_.hasParam(name)) return def;
    double d;
    int i;
    if (nh_.getParam(name, d)) return d;
    if (nh_.getParam(name, i)) return i;
    errors_ << "~" << name << " must be a number; ";
    return def;
  }
  int integer(const std::string& name, int def) {
    if (!nh_.hasParam(name)) return def;
    int i;
    if (nh_.getParam(name, i)) return i;
    errors_ << "~" << name << " must be an integer; ";
    return def;
  }
  bool flag(const std::string& name, bool def) {
    if (!nh_.hasParam(name)) return def;
    bool b;
    if (nh_.getParam(name, b)) return b;
    errors_ << "~" << name << " must be true or false; ";
    return def;
  }
  std::string str(const std::string& name, const std::string& def) {
    if (!nh_.hasParam(name)) return def;
    std::string s;
    if (nh_.getParam(name, s)) return s;
    errors_ << "~" << name << " must be a string; ";
    return def;
  }
  std::vector<double> list(const std::string& name, std::size_t size, std::vector<double> def) {
    if (!nh_.hasParam(name)) return def;
    XmlRpc::XmlRpcValue v;
    nh_.getParam(name, v);
    if (v.getType() == XmlRpc::XmlRpcValue::TypeArray && v.size() == 0) return {};  // [] = unset
    if (v.getType() != XmlRpc::XmlRpcValue::TypeArray || (size && static_cast<std::size_t>(v.size()) != size)) {
      errors_ << "~" << name << " must be a list of " << size << " numbers; ";
      return def;
    }
    std::vector<double> out;
    for (int i = 0; i < v.size(); ++i) {
      if (v[i].getType() == XmlRpc::XmlRpcValue::TypeDouble) out.push_back(static_cast<double>(v[i]));
      else if (v[i].getType() == XmlRpc::XmlRpcValue::TypeInt) out.push_back(static_cast<int>(v[i]));
      else {
        errors_ << "~" << name << "[" << i << "] must be a number; ";
        return def;
      }
    }
    return out;
  }
  void error(const std::string& e) { errors_ << e << "; "; }
  std::string errors() const { return errors_.str(); }

 private:
  ros::NodeHandle& nh_;
  std::ostringstream errors_;
};

}  // namespace vs_nav_perception
