// The table image parser (core::ParseTablesImage), then the controller on
// whatever it accepts: InitController and a few cycles. Most mutations break
// the CRC, so the harness repairs it: the checks behind the CRC see mutated
// fields too.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>

#include "core/cycle/controller.hpp"
#include "core/tables/crc32.hpp"
#include "core/tables/image_format.hpp"
#include "core/tables/image_scrub.hpp"
#include "core/tables/tables_view.hpp"
#include "fuzz_support.hpp"

namespace {

core::TablesView g_view;  // static like the firmware's: too large for a stack frame
core::ControllerState g_state;

void RunCycles(const core::TablesView& view) {
  const core::ControllerConfig config = core::DefaultControllerConfig();
  if (core::InitController(view, config, g_state) != core::Status::kOk) return;
  // Full reach out and down from the joints' mid-range: the filter meets the map.
  core::CycleInput in{};
  in.measured_valid = true;
  in.link = core::link::LinkReport{};  // a good link: the fuzzed image is what is under test
  if (view.has_kinematics) {
    for (std::size_t j = 0; j < core::kJointCount; ++j) {
      const std::int64_t mid = (std::int64_t{view.kinematics.joint_min[j].raw} + view.kinematics.joint_max[j].raw) / 2;
      in.measured.q[j].raw = static_cast<std::int32_t>(mid);
    }
  }
  in.command = {32767, 8000, -32767, 16000, false};
  core::CycleOutput out{};
  for (std::uint32_t i = 0; i < 3; ++i) {
    in.time_us = std::uint64_t{i} * config.period_us;
    core::Step(view, config, g_state, in, out);
    if (out.motion_enabled) in.measured = out.setpoint;  // a perfect plant
  }
}

// The repair's CRC, table-driven (the ROM test's, the same CRC-32): the
// parser's own bitwise pass still checks it, and that pass is the cost.
std::uint32_t RepairCrc(const std::uint8_t* image, std::size_t size) {
  constexpr std::uint8_t kZeros[4] = {0, 0, 0, 0};
  constexpr std::size_t kCrcAt = core::image::offset::kCrc;
  std::uint32_t crc = core::kCrc32Init;
  crc = core::Crc32UpdateFast(crc, image, kCrcAt);
  crc = core::Crc32UpdateFast(crc, kZeros, 4);
  crc = core::Crc32UpdateFast(crc, image + kCrcAt + 4, size - (kCrcAt + 4));
  return core::Crc32Finish(crc);
}

bool Parse(const std::uint8_t* image, std::size_t size, core::ImageFault& fault) {
  g_view = core::TablesView{};
  fault = core::ImageFault::kNone;
  return core::ParseTablesImage(image, size, core::kAnyMachine, g_view, fault) == core::Status::kOk;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace image = core::image;
  // An exact-size copy, so ASan sees any read past the end; new[] is 16-byte
  // aligned, as the parser wants.
  std::unique_ptr<std::uint8_t[]> copy(new std::uint8_t[size == 0 ? 1 : size]);
  if (size > 0) std::memcpy(copy.get(), data, size);
  std::uint8_t* bytes = copy.get();
  core::ImageFault fault{};
  if (size >= image::kHeaderBytes) {
    const std::uint32_t declared = image::ReadU32(bytes + image::offset::kImageSize);
    if (declared >= image::kHeaderBytes && declared <= size) {
      const std::uint32_t crc = RepairCrc(bytes, declared);
      if (crc != image::ReadU32(bytes + image::offset::kCrc)) {
        // The CRC check itself, on one input in 16 (each CRC pass costs as
        // much as the rest of the parse): never accepted as it came.
        if ((data[size - 1] & 15) == 0) fuzz::Require(!Parse(bytes, size, fault), "an image with a bad CRC is refused");
        image::WriteU32(bytes + image::offset::kCrc, crc);
      }
    }
  }
  const bool ok = Parse(bytes, size, fault);
  fuzz::Require(ok == (fault == core::ImageFault::kNone), "a refused image names its fault, an accepted one none");
  if (ok) RunCycles(g_view);
  return 0;
}
