// A test program, not the controller: proves that a cycle loop which stops
// kicking the watchdog ends in the safe state. It runs three cycles with
// kicks, then spins without kicking until the watchdog's NMI.
#include <cstdint>

#include "hal/hal.hpp"
#include "hal/mps2/board.hpp"

int main() {
  (void)hal::Init();
  for (int cycle = 0; cycle < 3; ++cycle) {
    (void)hal::WaitForNextCycle();
    hal::KickWatchdog();
  }
  hal::Log("watchdog probe: no more kicks");
  for (std::uint32_t spin = 0; spin < 400000000u; ++spin) __asm__ volatile("nop");
  hal::Log("watchdog probe: the watchdog never fired (wrong)");
  return 0;
}
