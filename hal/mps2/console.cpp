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

// False when the wait ran out: the character may be lost.
bool PutChar(char c) {
  // Bounded wait: a stuck UART must not hang a fault handler for ever.
  std::uint32_t spin = 0;
  for (; spin < 1000000u && (Reg(uart0::kState) & uart0::kStateTxFull) != 0; ++spin) {
  }
  Reg(uart0::kData) = static_cast<std::uint8_t>(c);
  return spin < 1000000u;
}

}  // namespace

bool ConsoleWrite(const char* text) {
  if (text == nullptr) return true;
  bool sent = true;
  for (std::uint32_t i = 0; i < 4096u && text[i] != '\0'; ++i) sent = PutChar(text[i]) && sent;
  return sent;
}

bool ConsoleWriteLine(const char* text) {
  const bool sent = ConsoleWrite(text);
  return PutChar('\n') && sent;
}

}  // namespace hal::mps2
