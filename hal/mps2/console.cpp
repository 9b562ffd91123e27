// The console on CMSDK UART0, polled: the cycle's telemetry and every log
// line. Polling keeps it usable from fault handlers, with interrupts off.
#include "hal/mps2/board.hpp"
#include "hal/mps2/mps2_registers.hpp"

namespace hal::mps2 {

void ConsoleInit() {
  Reg(uart0::kBaudDiv) = 16;  // the smallest divisor; QEMU ignores the rate
  Reg(uart0::kCtrl) = uart0::kCtrlTxEnable;
}

namespace {

constexpr std::uint32_t kMaxSpins = 1000000u;
// A character's wait ran out since the write began. Set only on that rare
// path, so the common one costs each character what it did. (A fault
// handler that writes in between may reset it: it ends the run anyway.)
bool g_stalled = false;

void PutChar(char c) {
  // Bounded wait: a stuck UART must not hang a fault handler for ever.
  std::uint32_t spin = 0;
  for (; spin < kMaxSpins && (Reg(uart0::kState) & uart0::kStateTxFull) != 0; ++spin) {
  }
  if (spin == kMaxSpins) g_stalled = true;  // the character may be lost
  Reg(uart0::kData) = static_cast<std::uint8_t>(c);
}

void PutText(const char* text) {
  if (text == nullptr) return;
  for (std::uint32_t i = 0; i < 4096u && text[i] != '\0'; ++i) PutChar(text[i]);
}

}  // namespace

bool ConsoleWrite(const char* text) {
  g_stalled = false;
  PutText(text);
  return !g_stalled;
}

bool ConsoleWriteLine(const char* text) {
  g_stalled = false;
  PutText(text);
  PutChar('\n');
  return !g_stalled;
}

}  // namespace hal::mps2
