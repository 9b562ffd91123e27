// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320), the same as zlib's,
// so an image can be checked with standard tools. Table-free: 8 bounded
// steps per byte keep it small in flash; it runs once at boot.
#pragma once

#include <cstddef>
#include <cstdint>

namespace core {

inline constexpr std::uint32_t kCrc32Init = 0xFFFFFFFFu;

// Feed bytes into a running (un-finalised) CRC.
constexpr std::uint32_t Crc32Update(std::uint32_t crc, const std::uint8_t* data, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int b = 0; b < 8; ++b) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc;
}

constexpr std::uint32_t Crc32Finish(std::uint32_t crc) { return crc ^ 0xFFFFFFFFu; }

constexpr std::uint32_t Crc32(const std::uint8_t* data, std::size_t size) {
  return Crc32Finish(Crc32Update(kCrc32Init, data, size));
}

}  // namespace core
