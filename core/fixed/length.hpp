// Lengths: micrometres in int32 (±2147 m, resolution 1 µm). A 20 m site needs
// 2e7 µm, two orders of magnitude below the limit, so sums of a few lengths
// never saturate in practice; they still saturate rather than wrap.
#pragma once

#include <cstdint>

#include "core/fixed/fixed_math.hpp"

namespace core {

inline constexpr std::int32_t kUmPerMm = 1000;
inline constexpr std::int32_t kUmPerM = 1000000;

// A point or displacement in micrometres.
struct Vec3Um {
  std::int32_t x;
  std::int32_t y;
  std::int32_t z;

  friend constexpr bool operator==(const Vec3Um&, const Vec3Um&) = default;
};

constexpr Vec3Um Add(const Vec3Um& a, const Vec3Um& b) {
  return {fx::AddSat(a.x, b.x), fx::AddSat(a.y, b.y), fx::AddSat(a.z, b.z)};
}
constexpr Vec3Um Sub(const Vec3Um& a, const Vec3Um& b) {
  return {fx::SubSat(a.x, b.x), fx::SubSat(a.y, b.y), fx::SubSat(a.z, b.z)};
}
constexpr bool IsZero(const Vec3Um& v) { return v.x == 0 && v.y == 0 && v.z == 0; }

// Squared Euclidean norm in µm², exact in uint64 for any int32 components.
constexpr std::uint64_t NormSquaredUm2(const Vec3Um& v) {
  const std::uint64_t x = fx::AbsU32(v.x);
  const std::uint64_t y = fx::AbsU32(v.y);
  const std::uint64_t z = fx::AbsU32(v.z);
  // Each square is < 2^62; the sum of three can exceed 2^63 only for
  // lengths beyond 2000 km, far outside any site.
  return x * x + y * y + z * z;
}

// Euclidean norm rounded up, so that a distance budget built from it stays
// conservative.
constexpr std::uint32_t NormCeilUm(const Vec3Um& v) { return fx::IsqrtCeil64(NormSquaredUm2(v)); }

// Largest absolute component: the per-axis displacement bound.
constexpr std::uint32_t MaxAbsComponentUm(const Vec3Um& v) {
  std::uint32_t m = fx::AbsU32(v.x);
  if (fx::AbsU32(v.y) > m) m = fx::AbsU32(v.y);
  if (fx::AbsU32(v.z) > m) m = fx::AbsU32(v.z);
  return m;
}

}  // namespace core
