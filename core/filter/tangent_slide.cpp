#include "core/filter/tangent_slide.hpp"

#include "core/fixed/fixed_math.hpp"

namespace core {
namespace {

// v scaled to length 2^14; false for the zero vector. |components| < 2^40 so
// the squares' sum fits 64 bits.
bool Normalise(std::int64_t vx, std::int64_t vy, std::int64_t vz, DirectionQ14& out) {
  const std::uint64_t norm2 =
      static_cast<std::uint64_t>(vx * vx) + static_cast<std::uint64_t>(vy * vy) + static_cast<std::uint64_t>(vz * vz);
  const std::int64_t norm = fx::Isqrt64(norm2);
  if (norm == 0) return false;
  out = {static_cast<std::int32_t>(fx::DivRound(vx * kQ14One, norm)),
         static_cast<std::int32_t>(fx::DivRound(vy * kQ14One, norm)),
         static_cast<std::int32_t>(fx::DivRound(vz * kQ14One, norm))};
  return true;
}

}  // namespace

CodeGradientSteps CodeGradient(const VoxelMapView& map, const VoxelIndex& v, WorkCounter& work) {
  work.voxel_reads += kMaxReadsPerCodeGradient;               // the six faces below, counted at once
  if (const std::uint8_t* const c = map.InteriorCentre(v)) {  // not on the border: fixed offsets
    const std::ptrdiff_t sy = map.geometry().nx;
    const std::ptrdiff_t sz = sy * map.geometry().ny;
    return {std::int32_t{c[1]} - c[-1], std::int32_t{c[sy]} - c[-sy], std::int32_t{c[sz]} - c[-sz]};
  }
  const VoxelMapView::Neighbourhood around(map, v);
  auto code = [&](int di, int dj, int dk) { return std::int32_t{around.At(di, dj, dk)}; };
  return {code(1, 0, 0) - code(-1, 0, 0), code(0, 1, 0) - code(0, -1, 0), code(0, 0, 1) - code(0, 0, -1)};
}

bool GradientSum::Direction(DirectionQ14& out) const {
  // Each term is at most 255 in magnitude and there are at most kMaxSpheres.
  return Normalise(x, y, z, out);
}

Vec3Um TangentSlide(const Vec3Um& d_um, const DirectionQ14& n, std::uint64_t* kept_um2) {
  const std::int64_t dot = std::int64_t{d_um.x} * n.x + std::int64_t{d_um.y} * n.y + std::int64_t{d_um.z} * n.z;
  if (dot >= 0) {
    *kept_um2 = NormSquaredUm2(d_um);
    return d_um;
  }
  // t = d - n (d·n): n is Q14, so n·dot carries 2^28.
  const std::int64_t one2 = std::int64_t{kQ14One} * kQ14One;
  const std::int64_t tx = d_um.x - fx::DivRound(n.x * dot, one2);
  const std::int64_t ty = d_um.y - fx::DivRound(n.y * dot, one2);
  const std::int64_t tz = d_um.z - fx::DivRound(n.z * dot, one2);
  *kept_um2 =
      static_cast<std::uint64_t>(tx * tx) + static_cast<std::uint64_t>(ty * ty) + static_cast<std::uint64_t>(tz * tz);
  const std::int64_t slid = fx::Isqrt64(*kept_um2);
  // The lift, rounded up so a slide of a few µm still rises.
  const std::int64_t lift = (slid + kLiftDivisor - 1) / kLiftDivisor;
  return {fx::SaturateToInt32(tx + fx::DivRound(n.x * lift, kQ14One)),
          fx::SaturateToInt32(ty + fx::DivRound(n.y * lift, kQ14One)),
          fx::SaturateToInt32(tz + fx::DivRound(n.z * lift, kQ14One))};
}

std::int64_t LengthUm(const Vec3Um& d_um) { return fx::Isqrt64(NormSquaredUm2(d_um)); }

Vec3Um Climb(std::int64_t length_um, const DirectionQ14& n) {
  return {fx::SaturateToInt32(fx::DivRound(n.x * length_um, kQ14One)),
          fx::SaturateToInt32(fx::DivRound(n.y * length_um, kQ14One)),
          fx::SaturateToInt32(fx::DivRound(n.z * length_um, kQ14One))};
}

Vec3Um Rise(std::int64_t length_um) { return {0, 0, fx::SaturateToInt32(length_um)}; }

}  // namespace core
