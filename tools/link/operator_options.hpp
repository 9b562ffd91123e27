// stickslip-operator's command line, checked whole before anything is sent.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "tools/link/endpoint.hpp"
#include "tools/link/operator_script.hpp"

namespace tools::link {

inline constexpr std::uint32_t kDefaultSourceId = 0x53544E31u;  // "STN1"

extern const char* const kOperatorUsage;

struct OperatorOptions {
  bool tcp = false;  // COBS over TCP, else UDP
  LinkAddress peer;
  std::uint32_t source_id = kDefaultSourceId;
  std::uint32_t destination_id = 0;
  double rate_hz = 50;
  std::chrono::nanoseconds period{20'000'000};
  std::uint64_t slot_count = 0;  // frames due over the duration
  OperatorScript script;         // a constant command is a one-phase script
  std::string log_path;          // empty: no log
  std::chrono::milliseconds linger{300};
};

// Throws ToolError naming the option (or the script's file and field).
OperatorOptions ParseOperatorOptions(int argc, char** argv);

}  // namespace tools::link
