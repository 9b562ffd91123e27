// A test probe, linked into a copy of the controller (board_main.cpp and
// the real loop): with -Wl,--wrap on hal::SendTelemetry it flips one bit of
// the table image in flash after one cycle (QEMU's flash is writable RAM),
// in the slice the ROM test checked in that very cycle: the worst case,
// seen only by the next pass. The loop must report the corruption within
// core::ImageScrubDetectionBoundCycles and hold the machine.
#include <cstdint>

#include "core/cycle/cycle_types.hpp"
#include "core/status.hpp"
#include "core/tables/image_format.hpp"
#include "core/tables/image_scrub.hpp"
#include "hal/common/text_line.hpp"
#include "hal/hal.hpp"

core::Status RealSendTelemetry(const core::TelemetryRecord& record) asm(
    "__real__ZN3hal13SendTelemetryERKN4core15TelemetryRecordE");
core::Status WrappedSendTelemetry(const core::TelemetryRecord& record) asm(
    "__wrap__ZN3hal13SendTelemetryERKN4core15TelemetryRecordE");

namespace {
constexpr std::uint32_t kFlipAfterCycle = 100;
}  // namespace

core::Status WrappedSendTelemetry(const core::TelemetryRecord& record) {
  const core::Status sent = RealSendTelemetry(record);
  if (record.cycle != kFlipAfterCycle) return sent;
  std::size_t slot_bytes = 0;
  const std::uint8_t* image = hal::TableImage(slot_bytes);
  const std::uint32_t image_bytes = core::image::ReadU32(image + core::image::offset::kImageSize);
  const std::uint32_t per_pass = core::ImageScrubCyclesPerPass(image_bytes);
  // Cycle c checked slice c mod per_pass; its middle byte.
  const std::uint32_t byte =
      (per_pass == 0 ? 0 : record.cycle % per_pass) * core::kImageScrubSliceBytes + core::kImageScrubSliceBytes / 2;
  if (byte >= image_bytes || image_bytes > slot_bytes) {
    hal::Log("rom probe: the image is too small to flip a bit in (wrong test data)");
    return sent;
  }
  auto* flash = reinterpret_cast<volatile std::uint8_t*>(reinterpret_cast<std::uintptr_t>(image));
  flash[byte] = static_cast<std::uint8_t>(flash[byte] ^ 0x10u);
  hal::Log(hal::TextLine()
               .Text("rom probe: bit 4 of table byte ")
               .Dec(byte)
               .Text(" flipped after cycle ")
               .Dec(record.cycle)
               .c_str());
  return sent;
}
