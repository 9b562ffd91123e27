// COBS (Consistent Overhead Byte Stuffing) for the link over a byte stream
// (UART): a payload is stuffed so it holds no 0x00, and 0x00 ends each
// frame. A receiver that starts mid-frame, or sees garbage, loses at most
// the frame it is in: the next 0x00 resynchronises it.
#pragma once

#include <cstddef>
#include <cstdint>

namespace core::link {

// The largest payload the deframer takes: a return frame (100 bytes) with room.
inline constexpr std::size_t kCobsMaxPayloadBytes = 128;

// Encoded size of a payload, without the 0x00 delimiter: one code byte per
// 254 data bytes, plus one.
constexpr std::size_t CobsEncodedBytes(std::size_t payload_bytes) { return payload_bytes + payload_bytes / 254 + 1; }

// Writes the encoded payload and its 0x00 delimiter into out. Returns the
// bytes written, or 0 (nothing usable) when out_capacity is too small.
std::size_t CobsEncode(const std::uint8_t* payload, std::size_t size, std::uint8_t* out, std::size_t out_capacity);

// Decodes one encoded frame (no delimiter) into out. Returns the payload
// size, or -1 if the frame is malformed (a 0x00 inside, a code running past
// the end) or does not fit out_capacity.
std::ptrdiff_t CobsDecode(const std::uint8_t* encoded, std::size_t size, std::uint8_t* out, std::size_t out_capacity);

enum class DeframeEvent : std::uint8_t {
  kNone = 0,  // byte stored, or an empty frame (0x00 0x00) skipped
  kFrame,     // a payload is ready: payload(), payload_size()
  kDropped,   // a malformed frame ended: counted, discarded
  kOversize,  // a frame longer than the buffer ended: counted, discarded
};

// Streaming receiver: push every byte as it arrives. The buffer is fixed;
// bytes beyond it are discarded until the next delimiter, never written.
class CobsDeframer {
 public:
  DeframeEvent Push(std::uint8_t byte);

  // Valid after Push returned kFrame, until the next Push.
  const std::uint8_t* payload() const { return payload_; }
  std::size_t payload_size() const { return payload_size_; }

  std::uint32_t frames() const { return frames_; }
  std::uint32_t dropped() const { return dropped_; }
  std::uint32_t oversize() const { return oversize_; }

 private:
  std::uint8_t encoded_[CobsEncodedBytes(kCobsMaxPayloadBytes)] = {};
  std::size_t encoded_size_ = 0;
  bool overflowed_ = false;
  std::uint8_t payload_[kCobsMaxPayloadBytes] = {};
  std::size_t payload_size_ = 0;
  std::uint32_t frames_ = 0;
  std::uint32_t dropped_ = 0;
  std::uint32_t oversize_ = 0;
};

}  // namespace core::link
