// The warning zones' outputs of a cycle (core/cycle/warning_zones.hpp): the
// warning output from the worst zone, and the incursion log's finished
// entries (core/cycle/incursion_log.hpp) as "INC" lines, a bounded number a
// cycle so that a burst of incursions cannot stretch the cycle's UART time.
#pragma once

#include <cstdint>

#include "core/cycle/controller.hpp"
#include "core/cycle/incursion_log.hpp"
#include "firmware/cycle_output.hpp"

namespace firmware {

// INC lines a cycle: one (at most 195 characters); the ring holds the rest.
inline constexpr std::uint32_t kIncursionLinesPerCycle = 1;

// After the cycle's telemetry: the output, then up to kIncursionLinesPerCycle entries.
void SendZoneOutputs(const core::TelemetryRecord& record, core::IncursionLog& log, OutputFailures& failures);

// At the end of a run: every open incursion finished (open=1) and every
// unread entry sent (at most kIncursionLogCapacity).
void FlushIncursionLog(core::IncursionLog& log, OutputFailures& failures);

}  // namespace firmware
