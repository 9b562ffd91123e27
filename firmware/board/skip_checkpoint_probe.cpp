// A test probe, linked into a copy of the controller (board_main.cpp and
// the real loop): with -Wl,--wrap on firmware::ProgramFlow::Pass it drops
// one checkpoint (kStepped) in one cycle, as a corrupted jump that skips
// code would. The loop must report the program-flow fault and withhold the
// watchdog's kick, so that the watchdog ends the run.
#include <cstdint>

#include "firmware/program_flow.hpp"
#include "hal/common/text_line.hpp"
#include "hal/hal.hpp"

void RealPass(firmware::ProgramFlow* flow,
              firmware::Checkpoint checkpoint) asm("__real__ZN8firmware11ProgramFlow4PassENS_10CheckpointE");
void WrappedPass(firmware::ProgramFlow* flow,
                 firmware::Checkpoint checkpoint) asm("__wrap__ZN8firmware11ProgramFlow4PassENS_10CheckpointE");

namespace {
constexpr std::uint32_t kSkipInCycle = 30;
std::uint32_t g_cycle = 0;
bool g_started = false;
}  // namespace

void WrappedPass(firmware::ProgramFlow* flow, firmware::Checkpoint checkpoint) {
  if (checkpoint == firmware::Checkpoint::kCycleStarted) {
    if (g_started) ++g_cycle;
    g_started = true;
  }
  if (g_cycle == kSkipInCycle && checkpoint == firmware::Checkpoint::kStepped) {
    hal::Log(hal::TextLine().Text("flow probe: checkpoint stepped skipped in cycle ").Dec(g_cycle).c_str());
    return;
  }
  RealPass(flow, checkpoint);
}
