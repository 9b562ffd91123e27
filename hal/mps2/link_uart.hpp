// The live operator link of the MPS2 boards: command frames in and return
// frames out on CMSDK APB UART1 (QEMU: the second -serial, e.g.
// -serial tcp:127.0.0.1:P,server=on,wait=off), each frame COBS-stuffed and
// ended by 0x00 (docs/link-format.md, "COBS framing for byte streams").
// The receive interrupt (IRQ 2, LinkUartRx_Handler) puts each byte into a
// ring as it arrives, also while the core sleeps until the next boundary;
// each cycle then takes what the ring holds, within the budget of
// hal/mps2/link_stream.hpp. Transmission is polled. Used only when the run
// script's operator source (byte 76) is live; a scripted run never touches
// UART1 and enables no interrupt.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/link/link_frame.hpp"
#include "core/link/operator_link.hpp"
#include "core/status.hpp"

namespace hal::mps2 {

// UART1 on, receiver and transmitter; logs what the link is.
void LinkUartInit();
// A new cycle's budgets (called when the cycle's boundary is taken).
void LinkUartStartCycle();
// The next frame of this cycle, for hal::ReceiveOperatorFrame. Each frame is
// also printed on the console as "RXF <cycle> <hex>", and a lost byte as
// "RXE <cycle> overrun", before the cycle's TLM line: the host replays
// exactly these (host_tests/firmware/live_replay_check.cpp).
[[nodiscard]] core::Status LinkUartReceive(std::uint32_t cycle, std::uint8_t (&buffer)[core::link::kReceiveBufferBytes],
                                           std::size_t& size);
// One return frame, stuffed and delimited. kResourceExhausted when the
// transmitter stayed full past a bounded wait: the rest of the frame is not
// sent (the station's deframer drops the cut frame at the next delimiter).
[[nodiscard]] core::Status LinkUartSend(const std::uint8_t (&frame)[core::link::kReturnFrameBytes]);
// "LINK UART ..." at the run's end: bytes, frames, drops, oversize, overruns.
void LinkUartPrintSummary();

}  // namespace hal::mps2
