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

void PutChar(char c) {
  // Bounded wait: a stuck UART must not hang a fault handler for ever.
  for (std::uint32_t spin = 0; spin < 1000000u && (Reg(uart0::kState) & uart0::kStateTxFull) != 0; ++spin) {
  }
  Reg(uart0::kData) = static_cast<std::uint8_t>(c);
}

}  // namespace

void ConsoleWrite(const char* text) {
  if (text == nullptr) return;
  for (std::uint32_t i = 0; i < 4096u && text[i] != '\0'; ++i) PutChar(text[i]);
}

void ConsoleWriteLine(const char* text) {
  ConsoleWrite(text);
  PutChar('\n');
}

}  // namespace hal::mps2
