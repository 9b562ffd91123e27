#include "core/fixed/angle.hpp"

#include <bit>

#include "core/fixed/fixed_math.hpp"
#include "core/fixed/atan_table.hpp"
#include "core/fixed/quarter_sine_table.hpp"

namespace core {
namespace {

// round(pi / 2 * 2^30): radians per quarter turn in Q30.
constexpr std::int64_t kHalfPiQ30 = 1686629713;

// A quarter turn is 2^30 binary-angle units; each table step is 2^21 of them.
constexpr unsigned kQuarterBits = 30;
constexpr unsigned kSineStepBits = kQuarterBits - 9;
static_assert((1u << (kQuarterBits - kSineStepBits)) == kQuarterSineSteps);

constexpr std::int32_t ClampUnitQ30(std::int64_t v) {
  if (v > kQ30One) return kQ30One;
  if (v < -kQ30One) return -kQ30One;
  return static_cast<std::int32_t>(v);
}

}  // namespace

SinCosQ30 SinCos(BinaryAngle angle) {
  // The quarter turn, and the offset within it rounded to the nearest table
  // step: the remainder d is at most half a step, 1.5e-3 rad.
  const auto turn = static_cast<std::uint32_t>(angle.raw);
  const std::uint32_t quarter = turn >> kQuarterBits;
  const std::uint32_t within = turn & ((1u << kQuarterBits) - 1u);
  const std::uint32_t step = (within + (1u << (kSineStepBits - 1))) >> kSineStepBits;  // 0 .. 512
  const std::int32_t rest = static_cast<std::int32_t>(within) - static_cast<std::int32_t>(step << kSineStepBits);
  const std::int32_t sin_step = kQuarterSineQ30[step];
  const std::int32_t cos_step = kQuarterSineQ30[kQuarterSineSteps - step];

  // d in radians, Q40 (|d| < 1.7e9 units, so every product below is one
  // 32 x 32 -> 64 multiply). sin d = d - d^3/6 and cos d = 1 - d^2/2: the
  // terms left out are below 3e-13, a thousandth of an LSB of Q30.
  const auto d = static_cast<std::int32_t>((std::int64_t{rest} * kHalfPiQ30) >> 20);
  const auto half_d2 = static_cast<std::int32_t>((std::int64_t{d} * d) >> 41);
  const auto d3_over_6 = static_cast<std::int32_t>((std::int64_t{half_d2} * (d / 3)) >> 40);
  const std::int32_t sin_d = d - d3_over_6;

  // sin(a + d) = sin a cos d + cos a sin d; cos(a + d) = cos a cos d - sin a sin d.
  constexpr std::int64_t kHalfQ40 = std::int64_t{1} << 39;
  const std::int64_t s =
      sin_step + ((std::int64_t{cos_step} * sin_d - std::int64_t{sin_step} * half_d2 + kHalfQ40) >> 40);
  const std::int64_t c =
      cos_step - ((std::int64_t{sin_step} * sin_d + std::int64_t{cos_step} * half_d2 + kHalfQ40) >> 40);
  switch (quarter) {
    case 0: return {ClampUnitQ30(s), ClampUnitQ30(c)};
    case 1: return {ClampUnitQ30(c), ClampUnitQ30(-s)};
    case 2: return {ClampUnitQ30(-s), ClampUnitQ30(-c)};
    default: return {ClampUnitQ30(-c), ClampUnitQ30(s)};
  }
}

namespace {

// small / big in Q32 (at most 2^32), for 0 <= small <= big, big > 0, to a
// relative 2^-30. No 64-bit division (a long library call on the boards): a
// 16-bit reciprocal from one 32-bit division, one Newton step to 30 bits.
std::uint64_t RatioQ32(std::uint32_t small, std::uint32_t big) {
  const auto shift = static_cast<unsigned>(std::countl_zero(big));
  const std::uint32_t b = big << shift;  // in [2^31, 2^32)
  const std::uint32_t s = small << shift;
  const std::uint32_t r16 = 0xFFFFFFFFu / (b >> 16);                                              // ~2^48 / b, to 2^-15
  const std::uint64_t r0 = std::uint64_t{r16} << 15;                                              // ~2^63 / b
  const auto miss = static_cast<std::int64_t>((std::uint64_t{1} << 63) - std::uint64_t{b} * r0);  // |miss| < 2^50
  const std::int64_t r1 = static_cast<std::int64_t>(r0) + ((static_cast<std::int64_t>(r0) * (miss >> 32)) >> 31);
  const std::uint64_t t = (std::uint64_t{s} * static_cast<std::uint64_t>(r1)) >> 31;
  constexpr std::uint64_t kOneQ32 = std::uint64_t{1} << 32;
  return t > kOneQ32 ? kOneQ32 : t;
}

// atan(t) for t in [0, 1] in Q32, in binary angle units: the nearest table
// step and three Taylor terms (the fourth is below 1e-11 rad).
std::uint32_t AtanUnit(std::uint64_t t_q32) {
  const auto step = static_cast<std::uint32_t>((t_q32 + (1u << 23)) >> 24);  // 0 .. 256
  const auto e = static_cast<std::int32_t>(static_cast<std::int64_t>(t_q32) - (std::int64_t{step} << 24));
  const auto e2 = static_cast<std::int32_t>((std::int64_t{e} * e) >> 24);   // Q40, < 2^22
  const auto e3 = static_cast<std::int32_t>((std::int64_t{e2} * e) >> 32);  // Q40, < 2^14
  const std::int64_t curve = (std::int64_t{kAtanCubic[step]} * e3 - std::int64_t{kAtanCurve[step]} * e2) >> 9;
  const std::int64_t sum = std::int64_t{kAtanSlope[step]} * e + curve;  // Q33
  return static_cast<std::uint32_t>(kAtanStep[step] + ((sum + (std::int64_t{1} << 32)) >> 33));
}

}  // namespace

BinaryAngle PolarAngle(std::int32_t x_in, std::int32_t y_in) {
  if (x_in == 0 && y_in == 0) return {0};
  const std::uint32_t ax = fx::AbsU32(x_in);
  const std::uint32_t ay = fx::AbsU32(y_in);
  // Fold into the first octant, then unfold: 90° - a across the diagonal,
  // 180° - a for x < 0, -a for y < 0 (uint32, so 180° wraps to -180°).
  const bool steep = ay > ax;
  std::uint32_t a = AtanUnit(steep ? RatioQ32(ax, ay) : RatioQ32(ay, ax));
  if (steep) a = (1u << 30) - a;
  if (x_in < 0) a = (1u << 31) - a;
  if (y_in < 0) a = 0u - a;
  return {static_cast<std::int32_t>(a)};
}

PolarResult ToPolar(std::int32_t x_in, std::int32_t y_in) {
  // The magnitude comes exactly from the integer square root.
  const std::uint64_t x64 = fx::AbsU32(x_in);
  const std::uint64_t y64 = fx::AbsU32(y_in);
  const std::uint64_t norm2 = x64 * x64 + y64 * y64;
  std::uint64_t root = fx::Isqrt64(norm2);
  if (norm2 >= root * root + root + 1) ++root;  // round to nearest
  return {PolarAngle(x_in, y_in), static_cast<std::uint32_t>(root)};
}

}  // namespace core
