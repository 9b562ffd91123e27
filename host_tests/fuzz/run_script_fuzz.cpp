// The run script (hal::RunScript::Load), then the firmware's own loop
// (firmware::RunController against the host HAL) on every script it
// accepts, over a small valid table image. The loop runs after a valid run
// in the same process, as in a simulator that runs several scripts: state a
// run leaves behind must not reach the next one.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/tables/image_format.hpp"
#include "firmware/controller_loop.hpp"
#include "fuzz_support.hpp"
#include "fuzz_tables.hpp"
#include "hal/common/run_script.hpp"
#include "hal/host/host_backend.hpp"

namespace {

// A longer script only repeats cycles: bound the loop so one input stays
// within milliseconds (the loader itself sees every length).
constexpr std::uint32_t kMaxCycles = 48;

const std::vector<std::uint8_t>& Image() {
  static const std::vector<std::uint8_t> image = fuzz::SmallTables().Bytes();
  return image;
}

void RunLoop(const std::vector<std::uint8_t>& script) {
  hal::host::HostRun run;
  run.table_image = Image();
  run.run_script = script;
  if (hal::host::Configure(run) != core::Status::kOk) return;
  firmware::RunController();
}

// A valid 8-cycle script for the test machine: the run that precedes the first input.
std::vector<std::uint8_t> PrimingScript() {
  std::vector<std::uint8_t> s(hal::kRunScriptHeaderBytes + 8 * hal::kRunScriptCommandBytes, 0);
  core::image::WriteU32(s.data(), hal::kRunScriptMagic);
  core::image::WriteU16(s.data() + 4, hal::kRunScriptVersion);
  core::image::WriteU32(s.data() + 8, 8);             // cycles
  core::image::WriteU32(s.data() + 12, 10000);        // period µs
  core::image::WriteU32(s.data() + 32, 50000);        // plant lag µs
  core::image::WriteU32(s.data() + 36, 4096);         // encoder LSB
  core::image::WriteU32(s.data() + 64, 0x53544E31u);  // the operator station
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  RunLoop(PrimingScript());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);  // exact size: ASan sees overreads
  hal::RunScript script;
  const bool loaded = script.Load(bytes.data(), bytes.size()) == core::Status::kOk;
  fuzz::Require(loaded == (script.error()[0] == '\0'), "a refused script says why, an accepted one nothing");
  if (!loaded || script.settings().cycle_count > kMaxCycles) return 0;
  // Every command of an accepted script is readable, within its bounds.
  for (std::uint32_t i = 0; i < script.settings().cycle_count; ++i) {
    hal::ScriptedCommand c{};
    fuzz::Require(script.CommandAt(i, c), "an accepted script's cycle is readable");
    fuzz::Require(static_cast<std::uint8_t>(c.link_fault) <= hal::kScriptLinkFaultMax, "a known link fault");
  }

  RunLoop(bytes);
  return 0;
}
