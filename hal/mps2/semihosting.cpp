// The end of a run. Tests need QEMU's exit code, which only semihosting can
// give (SYS_EXIT_EXTENDED, so A32/T32 code can pass a status); a board
// built without STICKSLIP_SEMIHOSTING parks in the safe state instead,
// where a real watchdog would reset it.
#include "hal/hal.hpp"
#include "hal/mps2/board.hpp"

namespace hal::mps2 {

[[noreturn]] void Exit(int code) {
  hal::CommandSafeState();
#if defined(STICKSLIP_SEMIHOSTING) && STICKSLIP_SEMIHOSTING
  constexpr std::uint32_t kSysExitExtended = 0x20;
  constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;
  const std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(code)};
  __asm__ volatile("mov r0, %0\n\tmov r1, %1\n\tbkpt 0xab"
                   :
                   : "r"(kSysExitExtended), "r"(block)
                   : "r0", "r1", "memory");
#else
  (void)code;
#endif
  for (;;) {
    __asm__ volatile("wfi");
  }
}

}  // namespace hal::mps2
