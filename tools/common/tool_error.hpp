// The one error type of the host tools: it says where (file, and line or
// key), what was expected and what was found. Tools catch it in main(),
// print it and exit non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace tools {

class ToolError : public std::runtime_error {
 public:
  // where: "line 12", "obstacles[2].size", or "" when the whole file is meant.
  ToolError(const std::string& file, const std::string& where, const std::string& message)
      : std::runtime_error(Format(file, where, message)) {}

 private:
  static std::string Format(const std::string& file, const std::string& where, const std::string& message) {
    std::string s = file.empty() ? std::string("error") : file;
    if (!where.empty()) s += ": " + where;
    return s + ": " + message;
  }
};

}  // namespace tools
