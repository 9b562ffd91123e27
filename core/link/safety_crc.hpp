// The operator link's CRC-32: polynomial 0xF4ACFB13 (the one OPC UA Safety
// uses, chosen for safety protocols for its Hamming distance at short
// frame lengths), with the CRC-32/AUTOSAR parameters of the RevEng catalogue:
// reflected in and out, init 0xFFFFFFFF, final XOR 0xFFFFFFFF, check value
// 0x1697D06A over ASCII "123456789". docs/link-format.md says why.
//
// Bitwise and branch-free: every byte costs the same 8 steps whatever its
// value, so a frame's CRC takes constant time, and there is no table in flash.
#pragma once

#include <cstddef>
#include <cstdint>

namespace core::link {

inline constexpr std::uint32_t kSafetyCrcPolynomial = 0xF4ACFB13u;  // MSB-first form
inline constexpr std::uint32_t kSafetyCrcReflected = 0xC8DF352Fu;   // the same, bit-reversed (LSB-first)
inline constexpr std::uint32_t kSafetyCrcInit = 0xFFFFFFFFu;
inline constexpr std::uint32_t kSafetyCrcFinalXor = 0xFFFFFFFFu;
inline constexpr std::uint32_t kSafetyCrcCheck = 0x1697D06Au;  // CRC of "123456789"

// Feed bytes into a running (un-finalised) CRC.
constexpr std::uint32_t SafetyCrcUpdate(std::uint32_t crc, const std::uint8_t* data, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int b = 0; b < 8; ++b) crc = (crc >> 1) ^ (kSafetyCrcReflected & (0u - (crc & 1u)));
  }
  return crc;
}

constexpr std::uint32_t SafetyCrc(const std::uint8_t* data, std::size_t size) {
  return SafetyCrcUpdate(kSafetyCrcInit, data, size) ^ kSafetyCrcFinalXor;
}

}  // namespace core::link
