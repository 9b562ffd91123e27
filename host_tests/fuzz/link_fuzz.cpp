// The operator link's receive path on untrusted bytes, in two modes chosen
// by the first byte's low bit:
//  - raw: the input is a UART byte stream into the COBS deframer, each
//    payload it completes goes to the link monitor (which decodes it as a
//    command frame), and the whole input once more straight to the command
//    and return frame decoders, as a UDP datagram would;
//  - sender: the input drives a station that sends sealed frames (random
//    CRCs never pass, so the monitor's own checks would go unfuzzed): each
//    record picks the sequence step, the IDs, the send and arrival times,
//    the axes and an optional bit flip.
// Properties: a refused frame yields all-zero fields, an accepted one
// re-encodes to the same bytes and holds axes in range, each frame counts in
// exactly one class, a link that is not timed out has a good frame younger
// than the timeout, the deframer never returns more than its buffer.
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

void CheckMonitor(const core::link::LinkMonitor& monitor, std::uint32_t received, std::uint64_t now_us) {
  fuzz::Require(Sum(monitor.counters()) == received, "each frame counts in exactly one class");
  const core::link::LinkState state = monitor.Tick(now_us);
  if (state != core::link::LinkState::kTimedOut) {
    fuzz::Require(core::link::LastGoodAgeUs(monitor, now_us) < monitor.config().timeout_us,
                  "a live link has a recent good frame");
  }
}

constexpr std::uint32_t kStation = 7;
constexpr std::uint32_t kMachine = 9;
constexpr std::size_t kRecordBytes = 8;

// Record: step i8 | flags (bit0 wrong source, bit1 wrong destination, bit2
// acknowledge, bit3 flip the bit that byte 7 names) | send gap i16 (µs x 8,
// after 10 ms) | arrival delay u16 (µs x 2) | axis i16, for all four.
void RunSender(const std::uint8_t* data, std::size_t size) {
  core::link::LinkMonitor monitor(core::link::LinkConfig{kStation, kMachine});
  std::uint32_t sequence = 0;
  std::uint64_t sent_us = 1000000;
  std::uint64_t now_us = 0;
  std::uint32_t received = 0;
  for (std::size_t at = 0; at + kRecordBytes <= size; at += kRecordBytes) {
    const std::uint8_t* r = data + at;
    sequence += static_cast<std::uint32_t>(static_cast<std::int8_t>(r[0]));
    const auto gap = static_cast<std::int16_t>(r[2] | (r[3] << 8));
    sent_us = static_cast<std::uint64_t>(static_cast<std::int64_t>(sent_us) + 10000 + 8 * gap);
    const std::uint64_t arrival_us = sent_us + 2u * static_cast<std::uint32_t>(r[4] | (r[5] << 8));
    now_us = arrival_us > now_us ? arrival_us : now_us;  // the receiver's clock never runs back
    const auto axis = static_cast<std::int16_t>(r[6] | (r[7] << 8));
    core::link::CommandFrame f{};
    f.command = core::OperatorCommand{axis, static_cast<std::int16_t>(-axis / 2), 0, axis, (r[1] & 4u) != 0};
    f.sequence = sequence;
    f.source_id = (r[1] & 1u) != 0 ? kStation + 1 : kStation;
    f.destination_id = (r[1] & 2u) != 0 ? kMachine + 1 : kMachine;
    f.timestamp_us = sent_us;
    std::uint8_t frame[core::link::kCommandFrameBytes];
    core::link::EncodeCommandFrame(f, frame);
    if ((r[1] & 8u) != 0) frame[(r[7] >> 3) % sizeof(frame)] ^= static_cast<std::uint8_t>(1u << (r[7] & 7u));
    CheckDatagram(frame, sizeof(frame));
    const core::link::AcceptResult result = monitor.Accept(frame, sizeof(frame), now_us);
    ++received;
    if (result.event == core::link::FrameEvent::kGood) {
      fuzz::Require(result.frame.sequence == monitor.last_sequence(), "a good frame sets the sequence");
      fuzz::Require(monitor.Tick(now_us) != core::link::LinkState::kTimedOut, "a good frame revives the link");
    }
    CheckMonitor(monitor, received, now_us);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);  // exact size: ASan sees overreads
  if (size > 0 && (bytes[0] & 1u) != 0) {
    RunSender(bytes.data() + 1, bytes.size() - 1);
    return 0;
  }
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
    CheckMonitor(monitor, received, now_us);
  }
  fuzz::Require(deframer.frames() == received, "the deframer counts what it delivers");
  return 0;
}
