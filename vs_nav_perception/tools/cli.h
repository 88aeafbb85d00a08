// Command-line helpers of the offline tools.
#pragma once

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace vs_nav_perception::cli {

/// `n` comma-separated numbers from `s`; `error` gets "" or why not (`what` names the option).
inline std::vector<double> numbers(const std::string& s, std::size_t n, const std::string& what, std::string& error) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  error.clear();
  while (std::getline(ss, item, ',')) {
    char* end;
    const double d = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end) {
      error = what + ": '" + item + "' is not a number";
      return {};
    }
    v.push_back(d);
  }
  if (v.size() != n) error = what + " needs " + std::to_string(n) + " comma-separated numbers";
  return v;
}

}  // namespace vs_nav_perception::cli
