// A test probe, linked into a copy of the controller (board_main.cpp and
// the real loop): with -Wl,--wrap on hal::SendTelemetry it kicks the
// watchdog once more in one cycle, before the loop's own kick. That second
// kick within one period comes before the window opens: the HAL must
// report an early kick and end the run as on the watchdog's expiry.
#include <cstdint>

#include "core/cycle/cycle_types.hpp"
#include "core/status.hpp"
#include "hal/common/text_line.hpp"
#include "hal/hal.hpp"

core::Status RealSendTelemetry(const core::TelemetryRecord& record) asm(
    "__real__ZN3hal13SendTelemetryERKN4core15TelemetryRecordE");
core::Status WrappedSendTelemetry(const core::TelemetryRecord& record) asm(
    "__wrap__ZN3hal13SendTelemetryERKN4core15TelemetryRecordE");

namespace {
constexpr std::uint32_t kExtraKickInCycle = 30;
}  // namespace

core::Status WrappedSendTelemetry(const core::TelemetryRecord& record) {
  const core::Status sent = RealSendTelemetry(record);
  if (record.cycle != kExtraKickInCycle) return sent;
  hal::Log(hal::TextLine().Text("kick probe: an extra watchdog kick in cycle ").Dec(record.cycle).c_str());
  hal::KickWatchdog();
  return sent;
}
