// Shared by the libFuzzer harnesses. A host tool refuses bad input with a
// ToolError naming file and place; any other exception reaching the user is
// an "internal error", a defect: the harness aborts so libFuzzer keeps the
// input. Sanitizer reports (overflow, UB, leaks, huge allocations) are
// crashes of their own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <string>

#include "tools/common/tool_error.hpp"

namespace fuzz {

inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs `parse`; a ToolError is the expected refusal. Returns true when it
// returned normally (the input was accepted).
template <typename F>
bool AcceptsOrRefuses(F&& parse) {
  try {
    parse();
    return true;
  } catch (const tools::ToolError&) {
    return false;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: not a ToolError (the user would see \"internal error\"): %s\n", e.what());
    std::abort();
  }
}

// A property the code under test promises; its failure is a crash.
inline void Require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz: property violated: %s\n", what);
    std::abort();
  }
}

}  // namespace fuzz

#ifndef STICKSLIP_FUZZ_DATA_DIR
#error "STICKSLIP_FUZZ_DATA_DIR: the folder of the harnesses' data files (set by CMake)"
#endif
