// Integer arithmetic helpers shared by every fixed-point type.
//
// Rounding rule, used everywhere a product is narrowed: round half away from
// zero. It is symmetric (Round(-x) == -Round(x)), so mirrored geometry gives
// mirrored results and no direction is favoured.
// Saturation rule: a result beyond int32 clamps to INT32_MIN / INT32_MAX.
#pragma once

#include <cstdint>
#include <limits>

namespace core::fx {

inline constexpr std::int32_t kInt32Max = std::numeric_limits<std::int32_t>::max();
inline constexpr std::int32_t kInt32Min = std::numeric_limits<std::int32_t>::min();

constexpr std::int32_t SaturateToInt32(std::int64_t value) {
  if (value > kInt32Max) return kInt32Max;
  if (value < kInt32Min) return kInt32Min;
  return static_cast<std::int32_t>(value);
}

// value / 2^shift, rounded half away from zero. shift in [1, 62]. |value| must
// be below 2^62, which every product of two int32 satisfies.
constexpr std::int64_t RoundShiftRight(std::int64_t value, unsigned shift) {
  const std::int64_t half = std::int64_t{1} << (shift - 1);
  if (value >= 0) return (value + half) >> shift;
  return -((-value + half) >> shift);
}

// a * b / 2^frac_bits, rounded and saturated to int32.
constexpr std::int32_t MulShiftRound(std::int32_t a, std::int32_t b, unsigned frac_bits) {
  return SaturateToInt32(RoundShiftRight(std::int64_t{a} * b, frac_bits));
}

// Saturating int32 addition and subtraction.
constexpr std::int32_t AddSat(std::int32_t a, std::int32_t b) { return SaturateToInt32(std::int64_t{a} + b); }
constexpr std::int32_t SubSat(std::int32_t a, std::int32_t b) { return SaturateToInt32(std::int64_t{a} - b); }

constexpr std::int32_t Min(std::int32_t a, std::int32_t b) { return a < b ? a : b; }
constexpr std::int32_t Max(std::int32_t a, std::int32_t b) { return a > b ? a : b; }
constexpr std::int64_t Abs64(std::int64_t v) { return v < 0 ? -v : v; }
// |v| as uint32, correct for INT32_MIN too.
constexpr std::uint32_t AbsU32(std::int32_t v) {
  return v < 0 ? static_cast<std::uint32_t>(-(std::int64_t{v})) : static_cast<std::uint32_t>(v);
}

// Division rounded half away from zero. divisor > 0.
constexpr std::int64_t DivRound(std::int64_t dividend, std::int64_t divisor) {
  if (dividend >= 0) return (dividend + divisor / 2) / divisor;
  return -((-dividend + divisor / 2) / divisor);
}

// floor(sqrt(value)): bit-by-bit, exactly 32 iterations, no division.
constexpr std::uint32_t Isqrt64(std::uint64_t value) {
  std::uint64_t root = 0;
  std::uint64_t bit = std::uint64_t{1} << 62;
  for (int i = 0; i < 32; ++i) {  // bounded: one result bit per pass
    if (value >= root + bit) {
      value -= root + bit;
      root = (root >> 1) + bit;
    } else {
      root >>= 1;
    }
    bit >>= 2;
  }
  return static_cast<std::uint32_t>(root);
}

// ceil(sqrt(value)), exact for value <= (2^32 - 1)^2. Above that the true
// ceiling, 2^32, does not fit: the result saturates at UINT32_MAX instead of
// wrapping to 0. Sums of three squared int32 (NormCeilUm) stay below 3 * 2^62,
// inside the exact range.
constexpr std::uint32_t IsqrtCeil64(std::uint64_t value) {
  const std::uint32_t r = Isqrt64(value);
  if (r == 0xFFFFFFFFu) return r;
  return (std::uint64_t{r} * r < value) ? r + 1 : r;
}

}  // namespace core::fx
