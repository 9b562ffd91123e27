#include "hal/mps2/link_uart.hpp"

#include "hal/common/text_line.hpp"
#include "hal/mps2/board.hpp"
#include "hal/mps2/link_stream.hpp"
#include "hal/mps2/mps2_registers.hpp"

namespace hal::mps2 {
namespace {

// Per byte of a return frame: at the console's rate the UART empties in far
// fewer polls; a stuck one costs one such wait per cycle, not one per byte.
constexpr std::uint32_t kTxMaxSpins = 100000u;

struct LinkUart {
  LinkByteRing ring{};
  LinkStreamReceiver receiver{};
  std::uint32_t tx_frames = 0;
  std::uint32_t tx_stalls = 0;
};

constinit LinkUart g_link;

void PrintReceived(std::uint32_t cycle, const std::uint8_t* bytes, std::size_t size) {
  constexpr char kDigits[] = "0123456789abcdef";
  char hex[2 * core::link::kReceiveBufferBytes + 1];
  std::size_t n = 0;
  for (std::size_t i = 0; i < size && i < core::link::kReceiveBufferBytes; ++i) {
    hex[n++] = kDigits[bytes[i] >> 4];
    hex[n++] = kDigits[bytes[i] & 15u];
  }
  hex[n] = '\0';
  ConsoleWriteLine(TextLine().Text("RXF ").Dec(cycle).Text(" ").Text(n == 0 ? "-" : hex).c_str());
}

bool PutByte(std::uint8_t byte) {
  std::uint32_t spin = 0;
  for (; spin < kTxMaxSpins && (Reg(uart1::kState) & uart1::kStateTxFull) != 0; ++spin) {
  }
  if (spin == kTxMaxSpins) return false;
  Reg(uart1::kData) = byte;
  return true;
}

}  // namespace

void LinkUartInit() {
  Reg(uart1::kBaudDiv) = 16;  // the smallest divisor; QEMU ignores the rate
  Reg(uart1::kState) = uart1::kStateRxOverrun;
  Reg(uart1::kIntStatus) = uart1::kIntRx;
  Reg(uart1::kCtrl) = uart1::kCtrlTxEnable | uart1::kCtrlRxEnable | uart1::kCtrlRxIntEnable;
  Reg(nvic::kIser0) = 1u << uart1::kRxIrq;
  ConsoleWriteLine(TextLine()
                       .Text("operator link: live, COBS frames on UART1 at ")
                       .Hex32(static_cast<std::uint32_t>(uart1::kBase))
                       .Text(", at most ")
                       .Dec(kLinkRxBytesPerCycle)
                       .Text(" bytes a cycle")
                       .c_str());
}

void LinkUartStartCycle() { g_link.receiver.StartCycle(); }

core::Status LinkUartReceive(std::uint32_t cycle, std::uint8_t (&buffer)[core::link::kReceiveBufferBytes],
                             std::size_t& size) {
  const core::Status got = g_link.receiver.Receive(g_link.ring, buffer, size);
  if (got == core::Status::kOk) PrintReceived(cycle, buffer, size);
  if (got == core::Status::kDataLoss) ConsoleWriteLine(TextLine().Text("RXE ").Dec(cycle).Text(" overrun").c_str());
  return got;
}

core::Status LinkUartSend(const std::uint8_t (&frame)[core::link::kReturnFrameBytes]) {
  std::uint8_t stuffed[kLinkTxBytes];
  const std::size_t n = core::link::CobsEncode(frame, core::link::kReturnFrameBytes, stuffed, sizeof(stuffed));
  if (n == 0) return core::Status::kResourceExhausted;  // never: the buffer holds the largest frame
  for (std::size_t i = 0; i < n; ++i) {
    if (!PutByte(stuffed[i])) {
      ++g_link.tx_stalls;
      return core::Status::kResourceExhausted;
    }
  }
  ++g_link.tx_frames;
  return core::Status::kOk;
}

void LinkUartPrintSummary() {
  const LinkStreamStats& s = g_link.receiver.stats();
  ConsoleWriteLine(TextLine()
                       .Text("LINK UART rx_bytes=")
                       .Dec(s.bytes)
                       .Text(" frames=")
                       .Dec(s.frames)
                       .Text(" cut=")
                       .Dec(s.cut)
                       .Text(" dropped=")
                       .Dec(s.dropped)
                       .Text(" oversize=")
                       .Dec(s.oversize)
                       .Text(" overruns=")
                       .Dec(s.overruns)
                       .Text(" tx_frames=")
                       .Dec(g_link.tx_frames)
                       .Text(" tx_stalls=")
                       .Dec(g_link.tx_stalls)
                       .Text(" end")
                       .c_str());
}

}  // namespace hal::mps2

// Each received byte into the ring, as it comes: the core sleeps between
// cycles and the UART holds one byte, so only the interrupt keeps up. The
// interrupt is cleared before the data is read, so that a byte arriving
// after the read raises it again; bounded by the ring's size per entry.
extern "C" void LinkUartRx_Handler() {
  using hal::mps2::Reg;
  namespace uart1 = hal::mps2::uart1;
  Reg(uart1::kIntStatus) = uart1::kIntRx;
  for (std::uint32_t i = 0; i < hal::mps2::LinkByteRing::kBytes; ++i) {
    const std::uint32_t state = Reg(uart1::kState);
    if ((state & uart1::kStateRxOverrun) != 0) {
      Reg(uart1::kState) = uart1::kStateRxOverrun;  // write one to clear
      hal::mps2::g_link.ring.Lost();
    }
    if ((state & uart1::kStateRxFull) == 0) return;
    hal::mps2::g_link.ring.Push(static_cast<std::uint8_t>(Reg(uart1::kData) & 0xFFu));
  }
}
