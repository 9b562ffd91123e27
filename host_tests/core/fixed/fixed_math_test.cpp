// Integer helpers of core/fixed/fixed_math.hpp against an exact reference
// (__int128 or long double, host only), with the int32/int64 edges.
#include "core/fixed/fixed_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace {

using core::fx::AddSat;
using core::fx::DivRound;
using core::fx::Isqrt64;
using core::fx::IsqrtCeil64;
using core::fx::kInt32Max;
using core::fx::kInt32Min;
using core::fx::MulShiftRound;
using core::fx::RoundShiftRight;
using core::fx::SaturateToInt32;
using core::fx::SubSat;

using i128 = __int128;

// Exact value / 2^shift rounded half away from zero.
i128 RefRoundShift(i128 value, unsigned shift) {
  const i128 den = i128{1} << shift;
  const i128 mag = value < 0 ? -value : value;
  const i128 q = (2 * mag + den) / (2 * den);  // floor(mag/den + 1/2)
  return value < 0 ? -q : q;
}

std::int32_t RefSaturate(i128 v) {
  if (v > kInt32Max) return kInt32Max;
  if (v < kInt32Min) return kInt32Min;
  return static_cast<std::int32_t>(v);
}

i128 RefDivRound(i128 a, i128 b) {
  const i128 mag = a < 0 ? -a : a;
  const i128 q = (2 * mag + b) / (2 * b);
  return a < 0 ? -q : q;
}

// --- compile-time semantics -------------------------------------------------

static_assert(SaturateToInt32(std::int64_t{kInt32Max} + 1) == kInt32Max);
static_assert(SaturateToInt32(std::int64_t{kInt32Min} - 1) == kInt32Min);
static_assert(SaturateToInt32(-5) == -5);
static_assert(RoundShiftRight(3, 1) == 2);    // 1.5 -> 2
static_assert(RoundShiftRight(-3, 1) == -2);  // -1.5 -> -2: half away from zero
static_assert(RoundShiftRight(5, 2) == 1);    // 1.25 -> 1
static_assert(RoundShiftRight(-5, 2) == -1);
static_assert(RoundShiftRight(6, 2) == 2);  // 1.5 -> 2
static_assert(RoundShiftRight(-6, 2) == -2);
static_assert(RoundShiftRight(-1, 1) == -1);  // -0.5 -> -1
static_assert(RoundShiftRight(1, 1) == 1);
static_assert(MulShiftRound(kInt32Max, kInt32Max, 1) == kInt32Max);  // saturates
static_assert(MulShiftRound(kInt32Min, kInt32Max, 1) == kInt32Min);
static_assert(MulShiftRound(3, 1 << 29, 30) == 2);  // 1.5 -> 2
static_assert(MulShiftRound(-3, 1 << 29, 30) == -2);
static_assert(AddSat(kInt32Max, 1) == kInt32Max);
static_assert(AddSat(kInt32Min, -1) == kInt32Min);
static_assert(AddSat(kInt32Max, kInt32Min) == -1);
static_assert(SubSat(kInt32Min, 1) == kInt32Min);
static_assert(SubSat(kInt32Max, -1) == kInt32Max);
static_assert(SubSat(0, kInt32Min) == kInt32Max);
static_assert(DivRound(5, 2) == 3);
static_assert(DivRound(-5, 2) == -3);
static_assert(DivRound(4, 3) == 1);
static_assert(DivRound(-4, 3) == -1);
static_assert(DivRound(7, 7) == 1);
static_assert(Isqrt64(0) == 0);
static_assert(Isqrt64(1) == 1);
static_assert(Isqrt64(3) == 1);
static_assert(Isqrt64(4) == 2);
static_assert(Isqrt64(~std::uint64_t{0}) == 0xFFFFFFFFu);
static_assert(IsqrtCeil64(0) == 0);
static_assert(IsqrtCeil64(2) == 2);
static_assert(IsqrtCeil64(4) == 2);
static_assert(IsqrtCeil64(5) == 3);
static_assert(core::fx::AbsU32(kInt32Min) == 2147483648u);
static_assert(core::fx::Abs64(-7) == 7);
static_assert(core::fx::Min(-1, 2) == -1 && core::fx::Max(-1, 2) == 2);

// --- behaviour ---------------------------------------------------------------

TEST(FixedMath, SaturateToInt32MatchesClamp) {
  const std::int64_t edges[] = {0,
                                1,
                                -1,
                                kInt32Max,
                                kInt32Min,
                                std::int64_t{kInt32Max} + 1,
                                std::int64_t{kInt32Min} - 1,
                                std::numeric_limits<std::int64_t>::max(),
                                std::numeric_limits<std::int64_t>::min()};
  for (const std::int64_t v : edges) EXPECT_EQ(SaturateToInt32(v), RefSaturate(v)) << v;
  std::mt19937_64 rng(0x5a7u);
  for (int n = 0; n < 200000; ++n) {
    const auto v = static_cast<std::int64_t>(rng()) >> (rng() % 40);
    ASSERT_EQ(SaturateToInt32(v), RefSaturate(v)) << v;
  }
}

TEST(FixedMath, RoundShiftRightIsHalfAwayFromZeroBothSigns) {
  // Exhaustive over small values and every shift that fits them.
  for (std::int64_t v = -4096; v <= 4096; ++v) {
    for (unsigned s = 1; s <= 14; ++s) {
      ASSERT_EQ(RoundShiftRight(v, s), RefRoundShift(v, s)) << v << " >> " << s;
      // Symmetry: mirrored inputs give mirrored results.
      ASSERT_EQ(RoundShiftRight(-v, s), -RoundShiftRight(v, s)) << v << " >> " << s;
    }
  }
  // Exact halves of every shift, both signs.
  for (unsigned s = 1; s <= 61; ++s) {
    const std::int64_t half = std::int64_t{1} << (s - 1);
    EXPECT_EQ(RoundShiftRight(half, s), 1) << s;
    EXPECT_EQ(RoundShiftRight(-half, s), -1) << s;
    EXPECT_EQ(RoundShiftRight(half - 1, s), 0) << s;
    EXPECT_EQ(RoundShiftRight(-(half - 1), s), 0) << s;
    EXPECT_EQ(RoundShiftRight(3 * half, s), 2) << s;
    EXPECT_EQ(RoundShiftRight(-3 * half, s), -2) << s;
  }
  // Random 62-bit values (the documented domain) against __int128.
  std::mt19937_64 rng(0x5217u);
  for (int n = 0; n < 200000; ++n) {
    const auto v = static_cast<std::int64_t>(rng() >> 2) * ((rng() & 1) ? 1 : -1) >> (rng() % 50);
    const unsigned s = 1 + static_cast<unsigned>(rng() % 62);
    ASSERT_EQ(RoundShiftRight(v, s), RefRoundShift(v, s)) << v << " >> " << s;
  }
  // The largest product of two int32 values is 2^62 (INT32_MIN squared).
  EXPECT_EQ(RoundShiftRight(std::int64_t{1} << 62, 30), std::int64_t{1} << 32);
  EXPECT_EQ(RoundShiftRight(-(std::int64_t{1} << 62), 62), -1);
}

TEST(FixedMath, MulShiftRoundMatchesExactProduct) {
  const std::int32_t edges[] = {0, 1, -1, 2, -2, 1 << 15, -(1 << 15), 1 << 30, -(1 << 30), kInt32Max, kInt32Min};
  for (const std::int32_t a : edges) {
    for (const std::int32_t b : edges) {
      for (unsigned s = 1; s <= 62; ++s) {
        ASSERT_EQ(MulShiftRound(a, b, s), RefSaturate(RefRoundShift(i128{a} * b, s))) << a << "*" << b << ">>" << s;
      }
    }
  }
  std::mt19937_64 rng(0x3u);
  for (int n = 0; n < 200000; ++n) {
    const auto a = static_cast<std::int32_t>(rng());
    const auto b = static_cast<std::int32_t>(rng()) >> (rng() % 32);
    const unsigned s = 1 + static_cast<unsigned>(rng() % 40);
    ASSERT_EQ(MulShiftRound(a, b, s), RefSaturate(RefRoundShift(i128{a} * b, s))) << a << "*" << b << ">>" << s;
  }
}

TEST(FixedMath, AddSatSubSatAtTheEdges) {
  const std::int32_t edges[] = {0, 1, -1, 2, -2, kInt32Max, kInt32Max - 1, kInt32Min, kInt32Min + 1, 1 << 30};
  for (const std::int32_t a : edges) {
    for (const std::int32_t b : edges) {
      EXPECT_EQ(AddSat(a, b), RefSaturate(i128{a} + b)) << a << "+" << b;
      EXPECT_EQ(SubSat(a, b), RefSaturate(i128{a} - b)) << a << "-" << b;
    }
  }
  std::mt19937_64 rng(0x4u);
  for (int n = 0; n < 200000; ++n) {
    const auto a = static_cast<std::int32_t>(rng());
    const auto b = static_cast<std::int32_t>(rng());
    ASSERT_EQ(AddSat(a, b), RefSaturate(i128{a} + b));
    ASSERT_EQ(SubSat(a, b), RefSaturate(i128{a} - b));
  }
}

TEST(FixedMath, DivRoundIsHalfAwayFromZero) {
  for (std::int64_t a = -300; a <= 300; ++a) {
    for (std::int64_t b = 1; b <= 40; ++b) {
      ASSERT_EQ(DivRound(a, b), RefDivRound(a, b)) << a << "/" << b;
      ASSERT_EQ(DivRound(-a, b), -DivRound(a, b)) << a << "/" << b;
    }
  }
  std::mt19937_64 rng(0x5u);
  for (int n = 0; n < 200000; ++n) {
    // |dividend| + divisor/2 must fit int64: keep the dividend below 2^62.
    const auto a = static_cast<std::int64_t>(rng() >> 2) * ((rng() & 1) ? 1 : -1) >> (rng() % 60);
    const auto b = static_cast<std::int64_t>(1 + (rng() >> (2 + rng() % 60)));
    ASSERT_EQ(DivRound(a, b), RefDivRound(a, b)) << a << "/" << b;
  }
  EXPECT_EQ(DivRound(std::numeric_limits<std::int64_t>::max() - 1, 2), (std::int64_t{1} << 62) - 1);
  EXPECT_EQ(DivRound(std::numeric_limits<std::int64_t>::max() - 2, 2), (std::int64_t{1} << 62) - 1);  // x.5 up
  EXPECT_EQ(DivRound(-(std::numeric_limits<std::int64_t>::max() - 2), 2), -((std::int64_t{1} << 62) - 1));
}

// Exact reference: r = floor(sqrt(v)) iff r^2 <= v < (r+1)^2.
void ExpectFloorSqrt(std::uint64_t v) {
  const std::uint64_t r = Isqrt64(v);
  const unsigned __int128 r2 = static_cast<unsigned __int128>(r) * r;
  const unsigned __int128 r12 = static_cast<unsigned __int128>(r + 1) * (r + 1);
  ASSERT_LE(r2, v) << v;
  ASSERT_GT(r12, v) << v;
}

// ceil(sqrt(v)), where it fits uint32: (r-1)^2 < v <= r^2.
void ExpectCeilSqrt(std::uint64_t v) {
  const std::uint64_t r = IsqrtCeil64(v);
  ASSERT_GE(static_cast<unsigned __int128>(r) * r, v) << v;
  if (r > 0) {
    ASSERT_LT(static_cast<unsigned __int128>(r - 1) * (r - 1), v) << v;
  }
}

TEST(FixedMath, IsqrtExhaustiveSmallRange) {
  for (std::uint64_t v = 0; v <= (1u << 20); ++v) {
    ExpectFloorSqrt(v);
    ExpectCeilSqrt(v);
  }
}

TEST(FixedMath, IsqrtPerfectSquaresPlusMinusOne) {
  std::mt19937_64 rng(0x6u);
  for (int n = 0; n < 100000; ++n) {
    const std::uint64_t r =
        (n < 64) ? (std::uint64_t{1} << (n / 2)) - static_cast<std::uint64_t>(n % 2) : (rng() >> (rng() % 32 + 32));
    if (r > 0xFFFFFFFFull) continue;
    const std::uint64_t sq = r * r;
    ASSERT_EQ(Isqrt64(sq), r);
    ASSERT_EQ(IsqrtCeil64(sq), r);
    if (sq > 1) {
      ASSERT_EQ(Isqrt64(sq - 1), r - 1);
      ASSERT_EQ(IsqrtCeil64(sq - 1), r);
    }
    if (r > 0 && r < 0xFFFFFFFFull) {
      ASSERT_EQ(Isqrt64(sq + 1), r);
      ASSERT_EQ(IsqrtCeil64(sq + 1), r + 1);
    }
  }
}

TEST(FixedMath, IsqrtRandom64Bit) {
  std::mt19937_64 rng(0x7u);
  for (int n = 0; n < 200000; ++n) {
    const std::uint64_t v = rng() >> (rng() % 64);
    ExpectFloorSqrt(v);
    if (v <= 0xFFFFFFFE00000001ull) ExpectCeilSqrt(v);  // (2^32 - 1)^2: the result fits uint32
  }
}

TEST(FixedMath, IsqrtAtTheTop) {
  constexpr std::uint64_t kMax = ~std::uint64_t{0};
  constexpr std::uint64_t kTopSquare = 0xFFFFFFFE00000001ull;  // (2^32 - 1)^2
  EXPECT_EQ(Isqrt64(kMax), 0xFFFFFFFFu);
  EXPECT_EQ(Isqrt64(kTopSquare), 0xFFFFFFFFu);
  EXPECT_EQ(Isqrt64(kTopSquare - 1), 0xFFFFFFFEu);
  EXPECT_EQ(IsqrtCeil64(kTopSquare), 0xFFFFFFFFu);
  EXPECT_EQ(IsqrtCeil64(kTopSquare - 1), 0xFFFFFFFFu);
  // Above (2^32 - 1)^2 the true ceiling, 2^32, does not fit uint32. It must
  // saturate, never wrap to 0 (a zero distance bound would be unsafe and
  // absurd). Regression: it used to return 0.
  EXPECT_EQ(IsqrtCeil64(kTopSquare + 1), 0xFFFFFFFFu);
  EXPECT_EQ(IsqrtCeil64(kMax), 0xFFFFFFFFu);
  // Every sum of three squared int32 components stays in the exact range
  // (3 * 2^62 < kTopSquare), which is what NormCeilUm relies on.
  static_assert(3 * (std::uint64_t{1} << 62) < kTopSquare);
}

}  // namespace
