// The reader of the controller's "INC ..." lines (hal/common/zone_lines.hpp
// writes them): for the simulator's report and the station's replay.
// Hostile input: every field is required once, in range, and a bad line is
// refused with the field and what was expected.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tools {

struct IncursionRecord {
  std::uint64_t sequence = 0;
  std::uint32_t link = 0;
  std::string zone;  // "warning" or "stop"
  std::uint64_t start_cycle = 0;
  std::uint64_t start_time_us = 0;
  std::uint64_t duration_us = 0;
  std::uint64_t cycles = 0;
  std::int64_t min_clearance_um = 0;
  std::uint64_t min_cycle = 0;
  std::string min_outcome;
  std::uint32_t outcomes = 0;  // bit o: core::FilterOutcome o seen
  bool open = false;           // the run ended during it
  std::uint64_t lost = 0;      // the log's overflow counter when it was sent
};

// An "INC ..." line (trailing CR or spaces allowed). "" on success, else why not.
std::string ParseIncursionLine(const std::string& line, IncursionRecord& out);

// The INC lines of a text (a UART capture or a --tlm file), in order; a bad
// one throws ToolError naming `name` and its line.
std::vector<IncursionRecord> ParseIncursionLines(const std::vector<std::string>& lines, const std::string& name);

}  // namespace tools
