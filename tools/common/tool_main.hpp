// The frame every host tool's main() shares: the house's exit codes and the
// one way errors are printed ("<tool>: <where>: <what>"), so no tool says
// "internal error" or dies on an exception nobody caught.
#pragma once

#include <exception>
#include <iostream>
#include <string>

#include "tools/common/tool_error.hpp"

namespace tools {

// --help or -h anywhere after the program name.
inline bool WantsHelp(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") return true;
  }
  return false;
}

// body()'s exit code. A ToolError (bad input) exits 2; any other exception
// (a file system or socket failure, memory) exits `other_exit`; both print
// the reason under the tool's name.
template <typename Body>
int GuardedMain(const char* tool, int other_exit, Body&& body) {
  try {
    return body();
  } catch (const ToolError& e) {
    std::cerr << tool << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << tool << ": error: " << e.what() << "\n";
    return other_exit;
  }
}

}  // namespace tools
