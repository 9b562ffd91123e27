// A recorded run for the page's replay: the simulator's log.csv (one row per
// cycle, tools/sim/runner.cpp) or a board's telemetry ("TLM <hex>" lines, as
// the UART prints them or stickslip-sim --tlm writes them). Every field is
// checked: a bad one is a ToolError naming the file, line and column.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/common/incursion_line.hpp"
#include "tools/station/machine_view.hpp"
#include "tools/station/view_sample.hpp"

namespace tools::station {

inline constexpr std::size_t kMaxReplayBytes = 512u * 1024u * 1024u;
inline constexpr std::size_t kMaxReplayRows = 2'000'000;

struct Recording {
  std::string name;  // the file's name
  std::vector<ViewSample> samples;
  // The controller's incursion log: its INC lines, from a board's or the
  // simulator's telemetry stream (a log.csv has none).
  std::vector<IncursionRecord> incursions;
};

// Either format, told apart by the first line ("cycle,..." or a TLM line).
Recording LoadRecording(const std::string& path, std::size_t link_count);

// The samples' CSV columns, from a log.csv text (for the tests and the loader).
Recording ParseCycleCsv(const std::string& text, const std::string& name, std::size_t link_count);
Recording ParseTlmLines(const std::string& text, const std::string& name, std::size_t link_count);

// Where the contacts and faults begin: [{i, t, kind: "contact"|"fault", what}].
nlohmann::json ReplayEvents(const Recording& r);

// The incursion log for the page: {count, warning, stop, lost, least_mm,
// longest_s, list: [{seq, link, name, zone, t, dur, cycles, min_mm, outcome,
// open, i}]}, i the replay's sample at the incursion's start (-1: not in it).
nlohmann::json ReplayIncursions(const Recording& r, const std::vector<std::string>& link_names);

}  // namespace tools::station
