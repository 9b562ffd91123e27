#include "core/link/cobs.hpp"

namespace core::link {

std::size_t CobsEncode(const std::uint8_t* payload, std::size_t size, std::uint8_t* out, std::size_t out_capacity) {
  const std::size_t total = CobsEncodedBytes(size) + 1;
  if (out == nullptr || (payload == nullptr && size != 0) || out_capacity < total) return 0;
  std::size_t code_at = 0;  // where the current block's code byte goes
  std::size_t w = 1;
  std::uint8_t code = 1;  // 1 + data bytes in the current block
  for (std::size_t i = 0; i < size; ++i) {
    if (payload[i] != 0) {
      out[w++] = payload[i];
      ++code;
    }
    // A zero ends the block; so does a full one (254 data bytes, code 0xFF).
    if (payload[i] == 0 || code == 0xFF) {
      out[code_at] = code;
      code_at = w++;
      code = 1;
    }
  }
  out[code_at] = code;
  out[w++] = 0x00;
  return w;
}

std::ptrdiff_t CobsDecode(const std::uint8_t* encoded, std::size_t size, std::uint8_t* out, std::size_t out_capacity) {
  if (encoded == nullptr || out == nullptr) return -1;
  std::size_t r = 0;
  std::size_t w = 0;
  // Each pass consumes at least the code byte: at most `size` passes.
  while (r < size) {
    const std::uint8_t code = encoded[r++];
    if (code == 0 || size - r < static_cast<std::size_t>(code - 1)) return -1;
    for (std::size_t k = 1; k < code; ++k) {
      if (encoded[r] == 0 || w >= out_capacity) return -1;
      out[w++] = encoded[r++];
    }
    // A block shorter than 254 data bytes stood for a zero, except the last.
    if (code != 0xFF && r < size) {
      if (w >= out_capacity) return -1;
      out[w++] = 0;
    }
  }
  return static_cast<std::ptrdiff_t>(w);
}

DeframeEvent CobsDeframer::Push(std::uint8_t byte) {
  payload_size_ = 0;
  if (byte != 0) {
    if (encoded_size_ < sizeof(encoded_)) {
      encoded_[encoded_size_++] = byte;
    } else {
      overflowed_ = true;
    }
    return DeframeEvent::kNone;
  }
  const std::size_t size = encoded_size_;
  const bool overflowed = overflowed_;
  encoded_size_ = 0;
  overflowed_ = false;
  if (overflowed) {
    ++oversize_;
    return DeframeEvent::kOversize;
  }
  if (size == 0) return DeframeEvent::kNone;
  const std::ptrdiff_t decoded = CobsDecode(encoded_, size, payload_, sizeof(payload_));
  if (decoded < 0) {
    ++dropped_;
    return DeframeEvent::kDropped;
  }
  payload_size_ = static_cast<std::size_t>(decoded);
  ++frames_;
  return DeframeEvent::kFrame;
}

}  // namespace core::link
