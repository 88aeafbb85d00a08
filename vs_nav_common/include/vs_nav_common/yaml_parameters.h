// A nodelet's yaml (config/*.yaml) read through its parameter table (`forEachParameter(p,
// visit)`, found by argument-dependent lookup): for the offline tools that run a nodelet's
// core with its configuration, and for the tests that hold the shipped yaml to the code.
// Header-only, no ROS; needs yaml-cpp where it is included.
#pragma once

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>

#include <yaml-cpp/yaml.h>

namespace vs_nav_common {

/// Every scalar of `node` by its key path ("a/b"), as the ROS parameter server names them.
inline void flattenYaml(const YAML::Node& node, const std::string& prefix, std::map<std::string, YAML::Node>& out) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      flattenYaml(kv.second, prefix.empty() ? key : prefix + "/" + key, out);
    }
  } else {
    out[prefix] = node;
  }
}

/// The table's parameters found in `file` over `p`: "" or every problem (unreadable file, a
/// value of the wrong type, a key that is neither the table's nor one of `other_keys`, the
/// nodelet's own), named. `found`: the table's keys the file has.
template <class Params>
std::string loadYamlParameters(const std::string& file, Params& p, const std::set<std::string>& other_keys,
                               std::set<std::string>* found = nullptr) {
  std::map<std::string, YAML::Node> values;
  try {
    flattenYaml(YAML::LoadFile(file), "", values);
  } catch (const YAML::Exception& e) {
    return file + ": " + e.what();
  }
  std::ostringstream err;
  std::set<std::string> used;
  forEachParameter(p, [&](const char* key, auto& value) {
    const auto it = values.find(key);
    if (it == values.end()) return;
    used.insert(key);
    try {
      value = it->second.as<std::decay_t<decltype(value)>>();
    } catch (const YAML::Exception&) {
      err << file << ": " << key << " has the wrong type; ";
    }
  });
  for (const auto& kv : values)
    if (!used.count(kv.first) && !other_keys.count(kv.first)) err << file << ": unknown parameter " << kv.first << "; ";
  if (found) *found = used;
  return err.str();
}

/// "" when `file` gives every parameter of the table its default in `Params{}` (to the yaml's
/// decimals: 1e-9 relative), nothing else but `other_keys`, else every difference, named.
template <class Params>
std::string yamlDiffersFromDefaults(const std::string& file, const std::set<std::string>& other_keys) {
  Params loaded{}, defaults{};
  std::set<std::string> found;
  std::string err = loadYamlParameters(file, loaded, other_keys, &found);
  if (found.empty()) return err.empty() ? file + ": none of the parameters is there" : err;  // unreadable
  std::map<std::string, double> a;
  forEachParameter(defaults, [&](const char* key, auto& v) { a[key] = static_cast<double>(v); });
  forEachParameter(loaded, [&](const char* key, auto& v) {
    const double d = a[key], l = static_cast<double>(v);
    if (!found.count(key)) err += file + ": " + key + " is read but not there; ";
    else if (!(std::abs(l - d) <= 1e-9 * std::max(1.0, std::abs(d))))
      err += file + ": " + key + " is " + std::to_string(l) + ", the code's default " + std::to_string(d) + "; ";
  });
  return err;
}

}  // namespace vs_nav_common
