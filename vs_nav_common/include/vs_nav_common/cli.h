// The command line of every vs_nav offline tool and benchmark, through boost::program_options,
// so that all answer the same way: --help (-h) prints the usage on stdout and exits 0; an
// unknown option, a missing or malformed value, or a check of the tool's own prints
// "TOOL: why" and the usage on stderr and exits 2. Header-only, ROS-free.
#pragma once

#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

namespace vs_nav_common::cli {

namespace po = boost::program_options;

class Command {
 public:
  /// `synopsis`: the usage line after the tool's name; `description`: what it does.
  Command(std::string name, std::string synopsis, std::string description)
      : name_(std::move(name)), synopsis_(std::move(synopsis)), description_(std::move(description)),
        options_("options") {
    options_.add_options()("help,h", "this help");
  }

  /// Adds options: add()("name", po::value<T>(&var)->default_value(x), "what, unit").
  po::options_description_easy_init add() { return options_.add_options(); }
  /// Arguments without an option name fill `option` (in order; -1: any number of them).
  Command& positional(const char* option, int max_count = 1) {
    positional_.add(option, max_count);
    return *this;
  }

  /// Parses and stores into the bound variables; exits on --help (0) and on errors (2).
  po::variables_map parse(int argc, char** argv) {
    po::variables_map vm;
    try {
      po::store(po::command_line_parser(argc, argv).options(options_).positional(positional_).run(), vm);
      if (vm.count("help")) {
        usage(std::cout);
        std::exit(0);
      }
      po::notify(vm);
    } catch (const po::error& e) {
      fail(e.what());
    }
    return vm;
  }

  [[noreturn]] void fail(const std::string& why) const {
    std::cerr << name_ << ": " << why << "\n";
    usage(std::cerr);
    std::exit(2);
  }

  void usage(std::ostream& os) const {
    os << "usage: " << name_ << " " << synopsis_ << "\n";
    if (!description_.empty()) os << "\n" << description_ << "\n";
    os << "\n" << options_;
  }

 private:
  std::string name_, synopsis_, description_;
  po::options_description options_;
  po::positional_options_description positional_;
};

/// `n` comma-separated numbers from `s` (n = 0: any count); `error` gets "" or why not
/// (`what` names the option).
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
  if (n && v.size() != n) error = what + " needs " + std::to_string(n) + " comma-separated numbers";
  return v;
}

/// The same, exiting through `cmd.fail` when `s` is not `n` numbers.
inline std::vector<double> numbers(const Command& cmd, const std::string& s, std::size_t n, const std::string& what) {
  std::string error;
  std::vector<double> v = numbers(s, n, what, error);
  if (!error.empty()) cmd.fail(error);
  return v;
}

}  // namespace vs_nav_common::cli
