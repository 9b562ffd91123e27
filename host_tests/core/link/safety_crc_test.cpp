// The link's CRC-32 (core/link/safety_crc.hpp) against an independent
// reference: the textbook MSB-first shift register on polynomial 0xF4ACFB13,
// with the reflections done explicitly (the production code instead shifts
// LSB-first with the bit-reversed polynomial).
#include "core/link/safety_crc.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

namespace {

std::uint32_t Reflect(std::uint32_t v, int bits) {
  std::uint32_t r = 0;
  for (int i = 0; i < bits; ++i) r |= ((v >> i) & 1u) << (bits - 1 - i);
  return r;
}

// Bit by bit, most significant first: the definition of a CRC.
std::uint32_t ReferenceCrc(const std::uint8_t* data, std::size_t size) {
  std::uint32_t reg = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) {
    const std::uint32_t byte = Reflect(data[i], 8);
    for (int b = 7; b >= 0; --b) {
      const bool top = ((reg >> 31) ^ (byte >> b)) & 1u;
      reg <<= 1;
      if (top) reg ^= 0xF4ACFB13u;
    }
  }
  return Reflect(reg, 32) ^ 0xFFFFFFFFu;
}

TEST(SafetyCrc, CheckValueOf123456789MatchesTheReferenceAndTheCatalogue) {
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(ReferenceCrc(check, sizeof(check)), 0x1697D06Au);  // RevEng: CRC-32/AUTOSAR
  EXPECT_EQ(core::link::SafetyCrc(check, sizeof(check)), 0x1697D06Au);
  EXPECT_EQ(core::link::kSafetyCrcCheck, 0x1697D06Au);
  // Usable at compile time, as a frame's constant could need.
  static constexpr std::uint8_t kCheck[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  static_assert(core::link::SafetyCrc(kCheck, sizeof(kCheck)) == 0x1697D06Au);
}

TEST(SafetyCrc, ReflectedPolynomialIsTheBitReversedOne) {
  EXPECT_EQ(Reflect(core::link::kSafetyCrcPolynomial, 32), core::link::kSafetyCrcReflected);
}

TEST(SafetyCrc, MatchesTheReferenceOnRandomBuffers) {
  std::mt19937 rng(20261217);
  for (int round = 0; round < 300; ++round) {
    std::vector<std::uint8_t> data(rng() % 200);
    for (auto& b : data) b = static_cast<std::uint8_t>(rng());
    ASSERT_EQ(core::link::SafetyCrc(data.data(), data.size()), ReferenceCrc(data.data(), data.size()))
        << "size " << data.size();
  }
}

TEST(SafetyCrc, IncrementalEqualsOneShotAndEveryBitFlipChangesIt) {
  std::uint8_t data[40];
  for (std::size_t i = 0; i < sizeof(data); ++i) data[i] = static_cast<std::uint8_t>(i * 37 + 5);
  const std::uint32_t whole = core::link::SafetyCrc(data, sizeof(data));
  const std::uint32_t split =
      core::link::SafetyCrcUpdate(core::link::SafetyCrcUpdate(core::link::kSafetyCrcInit, data, 13), data + 13, 27) ^
      core::link::kSafetyCrcFinalXor;
  EXPECT_EQ(whole, split);
  for (std::size_t bit = 0; bit < 8 * sizeof(data); ++bit) {
    data[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    EXPECT_NE(core::link::SafetyCrc(data, sizeof(data)), whole) << "bit " << bit;
    data[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
  }
}

}  // namespace
