// The incursion log, as commercial machine control keeps one: an entry for
// every time a link leaves the clear zone (core/cycle/warning_zones.hpp),
// from its first cycle out of the clear zone to its first cycle back in.
// Each entry records when it began, the link, the most severe zone reached,
// the minimum clearance and when, the duration and the filter's outcomes.
//
// Fixed size, no heap: one open incursion per link, and the finished entries
// in a ring of kIncursionLogCapacity. When the ring is full a new entry
// overwrites the oldest unread one and the overflow counter counts it (the
// log keeps the most recent incursions, as a recorder does); the entries'
// sequence numbers then show the gap. Every loop is bounded by kMaxLinks or
// the capacity. The log is a pure function of the telemetry records fed to
// it, so the boards and the simulator keep the same log.
#pragma once

#include <cstdint>

#include "core/cycle/cycle_types.hpp"
#include "core/cycle/warning_zones.hpp"

namespace core {

inline constexpr std::uint32_t kIncursionLogCapacity = 16;

// Why an entry ended.
enum class IncursionEnd : std::uint8_t {
  kClear = 0,   // the link was back in the clear zone
  kRunEnd = 1,  // the run ended (CloseIncursions) while it lasted
};

struct IncursionEntry {
  std::uint32_t sequence;       // 0, 1, 2, ... in the order the incursions finished
  std::uint32_t link;           // LinkId
  Zone zone;                    // the most severe zone reached: warning or stop
  std::uint32_t start_cycle;    // its first cycle out of the clear zone
  std::uint64_t start_time_us;  // that cycle's time
  std::uint64_t duration_us;    // to the first clear cycle (or the last cycle seen at the run's end)
  std::uint32_t cycles;         // cycles out of the clear zone
  std::int32_t min_clearance_um;
  std::uint32_t min_cycle;    // the first cycle with that minimum
  FilterOutcome min_outcome;  // the filter's outcome in that cycle
  std::uint16_t outcomes;     // bit o: outcome o in at least one of its cycles
  IncursionEnd end;
};

struct IncursionLog {
  struct Open {
    bool active;
    IncursionEntry entry;
    std::uint64_t last_time_us;
  };
  Open open[kMaxLinks];
  IncursionEntry ring[kIncursionLogCapacity];
  std::uint32_t first;          // the oldest unread entry
  std::uint32_t count;          // unread entries
  std::uint32_t next_sequence;  // entries finished so far
  std::uint32_t overflow;       // entries overwritten before they were read
};

// One cycle's record: opens, extends and finishes the links' incursions
// from its zones (link_zones), clearances, outcome, cycle and time. A link
// in the unknown zone (no clearance computed) neither starts nor ends one.
void RecordIncursions(IncursionLog& log, const TelemetryRecord& record);

// Finishes every open incursion as of the last record (end kRunEnd), in
// link order.
void CloseIncursions(IncursionLog& log);

// The oldest unread entry into `out`; false (out untouched) when none.
bool PopIncursion(IncursionLog& log, IncursionEntry& out);

}  // namespace core
