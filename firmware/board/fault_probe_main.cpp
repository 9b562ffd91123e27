// A test program, not the controller: proves that a CPU fault latches a
// fault code, commands the safe state and says so on the UART. It runs one
// cycle of the HAL, then executes an undefined instruction (UsageFault).
#include <cstdint>

#include "hal/hal.hpp"
#include "hal/mps2/board.hpp"

int main() {
  (void)hal::Init();
  (void)hal::WaitForNextCycle();
  hal::Log("fault probe: executing an undefined instruction");
  __asm__ volatile("udf #0");
  hal::Log("fault probe: still running after the fault (wrong)");
  return 0;
}
