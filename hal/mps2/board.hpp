// The board services beneath the HAL that the firmware's startup and fault
// handlers need on the MPS2 boards: the console, the semihosting exit used by
// tests, and the fault latch. hal/mps2 implements them; firmware/board calls
// them. Nothing here allocates or uses float.
#pragma once

#include <cstdint>

#include "core/cycle/cycle_types.hpp"

namespace hal::mps2 {

// Exit codes of a QEMU run (semihosting SYS_EXIT_EXTENDED), for tests.
inline constexpr int kExitOk = 0;            // the script ran to its end
inline constexpr int kExitFaultLatched = 1;  // RunController ended with a latched fault
inline constexpr int kExitCpuFault = 3;      // a CPU fault handler ran
inline constexpr int kExitWatchdog = 4;      // the watchdog expired (NMI)

// The UART console. Safe to call before hal::Init() and from fault handlers.
// The writes return false when the UART stayed full past a bounded wait, so
// that some of the text may be lost (fault handlers do not care).
void ConsoleInit();
bool ConsoleWrite(const char* text);
bool ConsoleWriteLine(const char* text);

// Latch a CPU fault (first one wins), command the safe state and report it
// on the console. Returns the latched code.
core::FaultCode LatchCpuFault(core::FaultCode code, std::uint32_t exception_number, std::uint32_t faulting_pc);
core::FaultCode LatchedCpuFault();

// A watchdog kick before its window opened: latched as kWatchdog, safe state
// commanded, reported, and the run ends as on the watchdog's expiry.
[[noreturn]] void EarlyKickFault(std::uint32_t boundaries);

// End the run: under QEMU with semihosting, exit with `code`; without
// semihosting (STICKSLIP_SEMIHOSTING off), hold the safe state for ever.
[[noreturn]] void Exit(int code);

// Statistics of the run so far, printed once at its end.
void PrintRunSummary();

}  // namespace hal::mps2
