// The operator link over a byte stream, as the boards receive it: the
// receive interrupt puts each byte into a ring (LinkByteRing), and each
// cycle the HAL takes bytes from it into the COBS deframer
// (core/link/cobs.hpp); each completed payload is one frame for
// hal::ReceiveOperatorFrame. No registers here, so the host tests drive it.
//
// Per cycle the receiver takes at most kLinkRxBytesPerCycle bytes and never
// waits: a frame still arriving at the boundary is finished next cycle, and
// whatever is left stays in the ring. So a cycle's reception costs at most
// kLinkRxBytesPerCycle deframer steps, whatever the station sends.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/link/cobs.hpp"
#include "core/link/operator_link.hpp"
#include "core/status.hpp"

namespace hal::mps2 {

// Four command frames of 40 bytes are 4 x 42 bytes stuffed and delimited
// (core::link::kMaxFramesPerCycle); the rest is room for garbage between them.
inline constexpr std::uint32_t kLinkRxBytesPerCycle = 256;

// Bytes between the receive interrupt (the only producer) and the cycle (the
// only consumer), on one core: each side writes only its own index, so no
// lock is needed. A byte that finds the ring full is lost and counted; the
// cycle then reports an overrun. 4096 bytes, 16 cycles' budget: QEMU delivers
// received bytes from its main loop, and after the host has starved that loop
// it hands over a backlog of frames at once (seen under load: 20 steps in a
// burst, more than a 512-byte ring held); the cycle then works it off at up
// to four frames a cycle.
class LinkByteRing {
 public:
  static constexpr std::uint32_t kBytes = 4096;

  // The interrupt's side.
  void Push(std::uint8_t byte) {
    const std::uint32_t head = head_;
    if (head - tail_ >= kBytes) {
      lost_ = lost_ + 1;
      return;
    }
    bytes_[head % kBytes] = byte;
    head_ = head + 1;
  }
  // The receiving hardware lost bytes itself (its own overrun).
  void Lost() { lost_ = lost_ + 1; }

  // The cycle's side: the next byte, or none, or that bytes were lost since
  // the last call (reported once for each batch of losses).
  struct Next {
    enum class Kind : std::uint8_t { kNone, kByte, kLost };
    Kind kind;
    std::uint8_t byte;
  };
  Next Pop() {
    const std::uint32_t lost = lost_;
    if (lost != lost_seen_) {
      lost_seen_ = lost;
      return {Next::Kind::kLost, 0};
    }
    const std::uint32_t tail = tail_;
    if (tail == head_) return {Next::Kind::kNone, 0};
    const std::uint8_t byte = bytes_[tail % kBytes];
    tail_ = tail + 1;
    return {Next::Kind::kByte, byte};
  }

 private:
  volatile std::uint32_t head_ = 0;  // written by the interrupt only
  volatile std::uint32_t tail_ = 0;  // written by the cycle only
  volatile std::uint32_t lost_ = 0;  // written by the interrupt only
  std::uint32_t lost_seen_ = 0;
  volatile std::uint8_t bytes_[kBytes] = {};
};

struct LinkStreamStats {
  std::uint32_t bytes;     // taken from the port
  std::uint32_t frames;    // payloads handed on
  std::uint32_t cut;       // of them, longer than the receive buffer (handed on cut)
  std::uint32_t dropped;   // malformed COBS frames, discarded
  std::uint32_t oversize;  // longer than the deframer's buffer, discarded
  std::uint32_t overruns;  // bytes were lost before the ring (a transport fault each)
};

class LinkStreamReceiver {
 public:
  // A new cycle: its budget is full again.
  void StartCycle() { bytes_left_ = kLinkRxBytesPerCycle; }

  // The next frame: kOk with its bytes (cut to the buffer), kUnavailable when
  // none is complete within the cycle's budget, kDataLoss when bytes were
  // lost (the frame in progress is damaged; the deframer resynchronises at
  // the next delimiter, and whatever survives still meets the decoder).
  core::Status Receive(LinkByteRing& ring, std::uint8_t (&buffer)[core::link::kReceiveBufferBytes], std::size_t& size) {
    size = 0;
    while (bytes_left_ > 0) {
      const LinkByteRing::Next got = ring.Pop();
      if (got.kind == LinkByteRing::Next::Kind::kLost) {
        ++stats_.overruns;
        return core::Status::kDataLoss;
      }
      if (got.kind == LinkByteRing::Next::Kind::kNone) return core::Status::kUnavailable;
      --bytes_left_;
      ++stats_.bytes;
      if (Push(got.byte, buffer, size)) return core::Status::kOk;
    }
    return core::Status::kUnavailable;
  }

  const LinkStreamStats& stats() const { return stats_; }

 private:
  bool Push(std::uint8_t byte, std::uint8_t (&buffer)[core::link::kReceiveBufferBytes], std::size_t& size) {
    const core::link::DeframeEvent event = deframer_.Push(byte);
    if (event == core::link::DeframeEvent::kDropped) ++stats_.dropped;
    if (event == core::link::DeframeEvent::kOversize) ++stats_.oversize;
    if (event != core::link::DeframeEvent::kFrame) return false;
    const std::size_t n = deframer_.payload_size();
    size = n < core::link::kReceiveBufferBytes ? n : core::link::kReceiveBufferBytes;
    for (std::size_t i = 0; i < size; ++i) buffer[i] = deframer_.payload()[i];
    ++stats_.frames;
    if (n > size) ++stats_.cut;
    return true;
  }

  core::link::CobsDeframer deframer_{};
  std::uint32_t bytes_left_ = 0;
  LinkStreamStats stats_{};
};

// A return frame as the stream carries it: COBS-stuffed, then 0x00.
inline constexpr std::size_t kLinkTxBytes = core::link::CobsEncodedBytes(core::link::kReturnFrameBytes) + 1;

}  // namespace hal::mps2
