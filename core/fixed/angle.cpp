#include "core/fixed/angle.hpp"

#include "core/fixed/fixed_math.hpp"

namespace core {
namespace {

constexpr int kCordicSteps = 30;

// round(atan(2^-i) / 2pi * 2^32), generated offline.
constexpr std::int32_t kAtanTable[kCordicSteps] = {
    536870912, 316933406, 167458907, 85004756, 42667331, 21354465, 10679838, 5340245, 2670163, 1335087,
    667544,    333772,    166886,    83443,    41722,    20861,    10430,    5215,    2608,    1304,
    652,       326,       163,       81,       41,       20,       10,       5,       3,       1};

// prod 1/sqrt(1 + 2^-2i) over the steps, in Q30.
constexpr std::int64_t kCordicGainQ30 = 652032874;

constexpr std::int32_t ClampUnitQ30(std::int64_t v) {
  if (v > kQ30One) return kQ30One;
  if (v < -kQ30One) return -kQ30One;
  return static_cast<std::int32_t>(v);
}

}  // namespace

SinCosQ30 SinCos(BinaryAngle angle) {
  // Fold into [-90°, 90°], where CORDIC converges; remember the half turn.
  std::int64_t z = angle.raw;
  bool flip = false;
  if (z > (std::int64_t{1} << 30)) {
    z -= std::int64_t{1} << 31;
    flip = true;
  } else if (z < -(std::int64_t{1} << 30)) {
    z += std::int64_t{1} << 31;
    flip = true;
  }
  std::int64_t x = kCordicGainQ30;
  std::int64_t y = 0;
  for (int i = 0; i < kCordicSteps; ++i) {
    const std::int64_t xs = x >> i;
    const std::int64_t ys = y >> i;
    if (z >= 0) {
      x -= ys;
      y += xs;
      z -= kAtanTable[i];
    } else {
      x += ys;
      y -= xs;
      z += kAtanTable[i];
    }
  }
  if (flip) {
    x = -x;
    y = -y;
  }
  return {ClampUnitQ30(y), ClampUnitQ30(x)};
}

PolarResult ToPolar(std::int32_t x_in, std::int32_t y_in) {
  if (x_in == 0 && y_in == 0) return {{0}, 0};
  std::int64_t x = x_in;
  std::int64_t y = y_in;
  std::int64_t z = 0;
  // Rotate into the right half-plane by a half turn if needed.
  if (x < 0) {
    x = -x;
    y = -y;
    z = std::int64_t{1} << 31;
  }
  // Scale up so that the shifts keep precision; 2^24 headroom keeps the
  // CORDIC growth (x1.65) far from int64 overflow.
  constexpr unsigned kScaleBits = 24;
  x <<= kScaleBits;
  y <<= kScaleBits;
  for (int i = 0; i < kCordicSteps; ++i) {
    const std::int64_t xs = x >> i;
    const std::int64_t ys = y >> i;
    if (y > 0) {
      x += ys;
      y -= xs;
      z += kAtanTable[i];
    } else {
      x -= ys;
      y += xs;
      z -= kAtanTable[i];
    }
  }
  const auto wrapped = static_cast<std::uint32_t>(static_cast<std::uint64_t>(z));
  // The magnitude comes exactly from the integer square root, not from the
  // CORDIC gain, which would cost precision.
  const std::uint64_t x64 = fx::AbsU32(x_in);
  const std::uint64_t y64 = fx::AbsU32(y_in);
  const std::uint64_t norm2 = x64 * x64 + y64 * y64;
  std::uint64_t root = fx::Isqrt64(norm2);
  if (norm2 >= root * root + root + 1) ++root;  // round to nearest
  return {{static_cast<std::int32_t>(wrapped)}, static_cast<std::uint32_t>(root)};
}

}  // namespace core
