// The scenario file (tools::sim::LoadScenario, which reads a path: the input
// goes through a per-process temporary file), then the compiler to a run
// script, whose output the run-script loader must accept.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz_support.hpp"
#include "hal/common/run_script.hpp"
#include "tools/sim/scenario.hpp"

namespace {

// Compiling costs 9 bytes and a little arithmetic per cycle: a longer
// scenario is compiled with its phases shortened in proportion, so one input
// stays within a millisecond (the loader sees every duration).
constexpr double kMaxCompiledCycles = 200;

// In memory (/dev/shm) where there is one: ext4 flushes a truncated file on close.
std::filesystem::path ScratchFolder() {
  std::error_code ec;
  if (std::filesystem::is_directory("/dev/shm", ec) && access("/dev/shm", W_OK) == 0) return "/dev/shm";
  return std::filesystem::temp_directory_path();
}

struct ScratchFile {
  std::string path = (ScratchFolder() / ("stickslip-fuzz-scenario-" + std::to_string(getpid()) + ".json")).string();
  ~ScratchFile() {
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
  }
};

const std::string& ScratchPath() {
  static const ScratchFile file;
  return file.path;
}

void Compile(tools::sim::Scenario s) {
  double seconds = 0;
  for (const tools::sim::Phase& p : s.phases) seconds += p.duration_s;
  if (!(s.period_s > 0) || !std::isfinite(seconds)) return;
  if (seconds / s.period_s > kMaxCompiledCycles) {
    const double shorten = kMaxCompiledCycles * s.period_s / seconds;
    for (tools::sim::Phase& p : s.phases) p.duration_s *= shorten;
    s.error.hold_s *= shorten;
  }
  const tools::sim::CompiledScript compiled = tools::sim::CompileRunScript(s, 0, 0);
  hal::RunScript script;
  fuzz::Require(script.Load(compiled.bytes.data(), compiled.bytes.size()) == core::Status::kOk,
                "a compiled scenario is a valid run script");
  fuzz::Require(script.settings().cycle_count == compiled.cycle_count, "the script holds every compiled cycle");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(ScratchPath(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) return 0;
  }
  fuzz::AcceptsOrRefuses([&] { Compile(tools::sim::LoadScenario(ScratchPath())); });
  return 0;
}
