// Minimal strict command-line parsing for the host tools: --name value and
// --flag options; anything unknown is an error that names it.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "tools/common/tool_error.hpp"

namespace tools {

class CliArgs {
 public:
  // value_options take a value; flag_options do not. Throws ToolError on an
  // unknown option or a missing value.
  CliArgs(int argc, char** argv, int first, const std::set<std::string>& value_options,
          const std::set<std::string>& flag_options)
      : program_(argc > 0 ? argv[0] : "tool") {
    for (int i = first; i < argc; ++i) {
      const std::string a = argv[i];
      if (a.rfind("--", 0) == 0 || (a.size() == 2 && a[0] == '-')) {
        if (flag_options.count(a)) {
          flags_.insert(a);
        } else if (value_options.count(a)) {
          if (i + 1 >= argc) throw ToolError("command line", a, "expected a value after " + a);
          values_[a] = argv[++i];
        } else {
          throw ToolError("command line", a, "unknown option (see --help)");
        }
      } else {
        positional_.push_back(a);
      }
    }
  }

  bool Flag(const std::string& name) const { return flags_.count(name) != 0; }
  bool Has(const std::string& name) const { return values_.count(name) != 0; }
  std::string Value(const std::string& name) const {
    const auto it = values_.find(name);
    if (it == values_.end()) throw ToolError("command line", name, "required option missing");
    return it->second;
  }
  std::string ValueOr(const std::string& name, const std::string& fallback) const {
    return Has(name) ? Value(name) : fallback;
  }
  double Number(const std::string& name, double fallback, double min, double max) const {
    if (!Has(name)) return fallback;
    const std::string v = Value(name);
    std::size_t used = 0;
    double d = 0;
    try {
      d = std::stod(v, &used);
    } catch (...) {
      used = 0;
    }
    if (used != v.size() || !(d >= min && d <= max)) {
      throw ToolError(
          "command line", name,
          "expected a number in [" + std::to_string(min) + ", " + std::to_string(max) + "], found \"" + v + "\"");
    }
    return d;
  }
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::string program_;
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
};

}  // namespace tools
