// Binary angles and integer trigonometry.
//
// An angle is an int32 where a full turn is 2^32, so wrap-around at ±180° is
// plain two's-complement overflow (done in uint32 to stay defined). sin and cos
// in Q2.30 come from a 513-entry quarter-sine table and a two-term Taylor step
// from the nearest entry (a few multiplies, no loop); atan2 and hypot from a
// 30-step CORDIC in vectoring mode, a loop of fixed length.
#pragma once

#include <cstdint>

namespace core {

inline constexpr unsigned kQ30Bits = 30;
inline constexpr std::int32_t kQ30One = std::int32_t{1} << kQ30Bits;

struct BinaryAngle {
  std::int32_t raw;  // 2^32 per turn: 1 LSB = 8.4e-8 degrees

  friend constexpr bool operator==(const BinaryAngle&, const BinaryAngle&) = default;
};

inline constexpr BinaryAngle kAngle90 = {std::int32_t{1} << 30};
inline constexpr BinaryAngle kAngleMinus90 = {-(std::int32_t{1} << 30)};

// Modular sum and difference: they wrap, which is what a turn does.
constexpr BinaryAngle AddWrap(BinaryAngle a, BinaryAngle b) {
  return {static_cast<std::int32_t>(static_cast<std::uint32_t>(a.raw) + static_cast<std::uint32_t>(b.raw))};
}
constexpr BinaryAngle SubWrap(BinaryAngle a, BinaryAngle b) {
  return {static_cast<std::int32_t>(static_cast<std::uint32_t>(a.raw) - static_cast<std::uint32_t>(b.raw))};
}

// Angles of exact millidegrees, for configuration constants. 2^32 / 360000.
// Whole turns are dropped first: INT32_MIN * 2^32 would overflow int64, and
// the remainder keeps mdeg's sign, so rounding half away from zero (never a
// tie: 2^26 * r / 5625 has an odd denominator) gives the same angle mod 2^32.
constexpr BinaryAngle AngleFromMillidegrees(std::int32_t mdeg) {
  const std::int64_t scaled = std::int64_t{mdeg % 360000} * (std::int64_t{1} << 32);
  const std::int64_t q = scaled >= 0 ? (scaled + 180000) / 360000 : -((-scaled + 180000) / 360000);
  return {static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(q)))};
}

struct SinCosQ30 {
  std::int32_t sin_q30;
  std::int32_t cos_q30;
};

// |error| <= 1.01 LSB of Q30 (9.4e-10) on each output; measured maximum
// 0.9987 LSB (host_tests/core/fixed/angle_test.cpp).
SinCosQ30 SinCos(BinaryAngle angle);

struct PolarResult {
  BinaryAngle angle;        // atan2(y, x); 0 for (0, 0)
  std::uint32_t magnitude;  // round(sqrt(x^2 + y^2)), same unit as x and y
};

// atan2(y, x) of an integer vector; 0 for (0, 0). |error| <= 2.5e-9 rad (1.7
// binary-angle units) for any vector; mirror images give exactly mirrored
// angles (host_tests/core/fixed/angle_test.cpp).
BinaryAngle PolarAngle(std::int32_t x, std::int32_t y);

// atan2 and hypot: PolarAngle, and the magnitude rounded to the nearest unit
// (an integer square root, which PolarAngle alone does not pay for).
PolarResult ToPolar(std::int32_t x, std::int32_t y);

}  // namespace core
