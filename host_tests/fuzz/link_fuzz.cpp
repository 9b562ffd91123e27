// The operator link's receive path on untrusted bytes: the input is a UART
// byte stream into the COBS deframer, each payload it completes goes to the
// link monitor (which decodes it as a command frame), and the whole input
// once more straight to the command and return frame decoders, as a UDP
// datagram would. Properties: a refused frame yields all-zero fields, an
// accepted one re-encodes to the same bytes and holds axes in range, the
// counters add up to the frames received, the deframer never returns more
// than its buffer.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/link/cobs.hpp"
#include "core/link/link_frame.hpp"
#include "core/link/link_monitor.hpp"
#include "fuzz_support.hpp"

namespace {

using core::link::FrameVerdict;

void CheckDatagram(const std::uint8_t* data, std::size_t size) {
  core::link::CommandFrame frame{};
  const FrameVerdict verdict = core::link::DecodeCommandFrame(data, size, frame);
  if (verdict != FrameVerdict::kOk) {
    fuzz::Require(frame == core::link::CommandFrame{}, "a refused command frame leaves no field behind");
  } else {
    std::uint8_t again[core::link::kCommandFrameBytes];
    core::link::EncodeCommandFrame(frame, again);
    fuzz::Require(std::memcmp(again, data, sizeof(again)) == 0, "an accepted command frame re-encodes to itself");
    const core::OperatorCommand& c = frame.command;
    for (const std::int16_t axis : {c.reach, c.swing, c.lift, c.curl}) {
      fuzz::Require(axis >= -1000 && axis <= 1000, "an accepted axis is within per-mille");
    }
  }
  core::link::ReturnFrame back{};
  if (core::link::DecodeReturnFrame(data, size, back) == FrameVerdict::kOk) {
    std::uint8_t again[core::link::kReturnFrameBytes];
    core::link::EncodeReturnFrame(back, again);
    fuzz::Require(std::memcmp(again, data, sizeof(again)) == 0, "an accepted return frame re-encodes to itself");
  }
}

std::uint32_t Sum(const core::link::LinkCounters& c) {
  return c.good + c.corruption + c.repetition + c.wrong_order + c.insertion + c.delay + c.masquerade + c.addressing;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);  // exact size: ASan sees overreads
  CheckDatagram(bytes.data(), bytes.size());

  core::link::CobsDeframer deframer;
  core::link::LinkMonitor monitor(core::link::LinkConfig{0, 0});
  std::uint32_t received = 0;
  std::uint64_t now_us = 0;
  for (const std::uint8_t b : bytes) {
    now_us += 100;  // a byte at 100 kBd
    if (deframer.Push(b) != core::link::DeframeEvent::kFrame) continue;
    fuzz::Require(deframer.payload_size() <= core::link::kCobsMaxPayloadBytes, "a payload fits the buffer");
    const std::vector<std::uint8_t> payload(deframer.payload(), deframer.payload() + deframer.payload_size());
    CheckDatagram(payload.data(), payload.size());
    monitor.Accept(payload.data(), payload.size(), now_us);
    ++received;
    (void)monitor.Tick(now_us);
  }
  fuzz::Require(Sum(monitor.counters()) == received, "each frame counts in exactly one class");
  fuzz::Require(deframer.frames() == received, "the deframer counts what it delivers");
  return 0;
}
