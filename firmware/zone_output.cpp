#include "firmware/zone_output.hpp"

#include "hal/hal.hpp"

namespace firmware {
namespace {

// The oldest unread entry, if any; a line that cannot be sent is counted.
void SendOne(core::IncursionLog& log, OutputFailures& failures) {
  core::IncursionEntry entry{};
  if (!core::PopIncursion(log, entry)) return;
  if (hal::SendIncursion(entry, log.overflow) != core::Status::kOk && failures.incursions_lost != UINT32_MAX) {
    ++failures.incursions_lost;
  }
}

}  // namespace

void SendZoneOutputs(const core::TelemetryRecord& record, core::IncursionLog& log, OutputFailures& failures) {
  hal::SetWarningOutput(core::WorstZone(record.link_zones));
  for (std::uint32_t i = 0; i < kIncursionLinesPerCycle; ++i) SendOne(log, failures);
}

void FlushIncursionLog(core::IncursionLog& log, OutputFailures& failures) {
  core::CloseIncursions(log);
  for (std::uint32_t i = 0; i < core::kIncursionLogCapacity; ++i) SendOne(log, failures);
}

}  // namespace firmware
