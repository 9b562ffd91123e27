// The fast path of the clearance passes, for clearance.cpp, cluster_bounds.cpp
// and the tests of the 32-bit form (host_tests/core/clearance/narrow_forms):
// not a public header. Everything is in an unnamed namespace, as it was when
// one source held it: each including source gets its own internal copy, and
// the compiler inlines and specialises it exactly as it did then (the
// Cortex-M cost in docs/performance.md depends on it).
#pragma once

#include <bit>
#include <cstdint>
#include <type_traits>

#include "core/clearance/clearance.hpp"
#include "core/fixed/fixed_math.hpp"

namespace core {
// NOLINTBEGIN(cert-dcl59-cpp,misc-definitions-in-headers): private header: internal linkage on purpose (see above)
namespace {

// A 64-bit host takes the wide form of a few steps (clearance below): same
// values, fewer instructions there.
constexpr bool kWideHost = sizeof(void*) >= 8;

// The per-sphere work of EvaluateClearance is the inner loop of every check
// of the cycle, so it has a fast path that gives bit-identical results to
// SphereClearanceUm(map, Apply(pose, c), r) with fewer operations, because the cycle's
// cost on a Cortex-M is dominated by it (docs/performance.md). It is written for a 32-bit core: three 32x32->64
// multiply-accumulates per axis, one 32x32->64 multiply per index, 32-bit
// compares, no 64x64 product and no libgcc helper.
//
//   s_a = row_a(R) . c                              (int64, exact)
//   q_a = round_half_away(s_a / 2^30)               = (s_a + 2^29 + (s_a >> 63)) >> 30
//   d_a = q_a + (t_a - o_a)                         (no saturation)
//   inside <=> 0 <= d_a < n_a * rho on every axis;  voxel i_a = d_a / rho
//
// Apply() instead saturates q_a to int32 (Rotate) and then q_a + t_a to
// int32 (Add), and Locate() subtracts the origin o_a. Both agree when, per
// axis, with L = o_a and U = o_a + n_a * rho (|L|, |U| < 2^31 by the view's
// ±2000 m bound):
//   (1) every |R_ij| <= 1.25 * 2^30 (then |s_a| <= 3.75 * 2^61: no overflow
//       here nor in Rotate; composed rotations may exceed 2^30 by a few LSB),
//       and
//   (2) L - t_a >= INT32_MIN + 1 and U - 1 - t_a <= INT32_MAX - 1.
// Proof sketch for one axis. If q_a fits int32, Rotate does not saturate and
// p_a = Sat(q_a + t_a): when q_a + t_a lies in [L, U) it is p_a itself, and
// when it does not, saturating cannot bring it into [L, U), which lies
// strictly inside int32. If q_a > INT32_MAX, Rotate returns INT32_MAX and
// p_a = Sat(INT32_MAX + t_a) >= U by (2), while q_a + t_a > INT32_MAX + t_a
// >= U too: both outside. Symmetrically for q_a < INT32_MIN with L.
// Links whose pose breaks (1) or (2) take the plain path.
//
// How d_a is formed on a 32-bit core. With K_a = (t_a - o_a) * 2^30 + 2^29
// per link pose (|t_a - o_a| < 2^31 by (2), so |K_a| < 2^61 + 2^29),
//   V_a = K_a + s_a - [s_a < 0],   d_a = floor(V_a / 2^30)   (= q_a + t_a - o_a).
// |V_a| < 2^61 + 2^29 + 3.75 * 2^61 + 1 < 1.5 * 2^63 can exceed int64, so
// K_a + s_a is summed modulo 2^64 (three 32x32->64 multiply-accumulates into
// K_a, SMLAL). A V_a outside [0, 2^62) could only wrap into [0, 2^62) from
// |V_a| >= 2^64 - 2^62 = 1.5 * 2^63, so
//   0 <= d_a < 2^32  <=>  0 <= V_a < 2^62  <=>  (V_a mod 2^64) < 2^62,
// a test of the high word alone; then d_a is the low 32 bits of V_a >> 30.
// The sign term only matters in a tie (s_a = 2^29 mod 2^30: the low 30 bits
// of K_a + s_a are all zero), and only then is s_a worked out, so the common
// case pays one test for the rounding. A 64-bit host does the same: adding
// [s_a < 0] always costs more than the test there, in instructions and in
// the registers that hold s_a.
struct FastLink {
  std::int32_t r[3][3];
  std::uint64_t k[3];  // K_a modulo 2^64
  bool usable;
};

[[maybe_unused]] FastLink PrepareLink(const VoxelMapView& map, const PoseUm& pose) {
  FastLink f;  // every member written below: no zeroing on the cycle's path
  const VoxelGridGeometry& g = map.geometry();
  const std::int32_t origin[3] = {g.origin_um.x, g.origin_um.y, g.origin_um.z};
  const std::int32_t translation[3] = {pose.translation_um.x, pose.translation_um.y, pose.translation_um.z};
  const std::uint16_t n[3] = {g.nx, g.ny, g.nz};
  f.usable = true;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      f.r[a][b] = pose.rotation.m[a][b];
      f.usable = f.usable && fx::Abs64(f.r[a][b]) <= std::int64_t{kQ30One} + (std::int64_t{kQ30One} >> 2);
    }
    const std::int64_t lo = origin[a];
    const std::int64_t hi = lo + std::int64_t{n[a]} * g.voxel_um;  // U, exclusive
    f.usable = f.usable && lo - translation[a] >= std::int64_t{fx::kInt32Min} + 1 &&
               hi - 1 - translation[a] <= std::int64_t{fx::kInt32Max} - 1;
    // |offset| < 2^32 always (two int32): no overflow here, usable or not.
    const std::int64_t offset = std::int64_t{translation[a]} - lo;
    f.k[a] = static_cast<std::uint64_t>(offset * (std::int64_t{1} << kQ30Bits) + (std::int64_t{1} << (kQ30Bits - 1)));
  }
  return f;
}

// V_a of one axis (above), modulo 2^64. Each product is exact (|R_ij| <=
// 1.25 * 2^30, so |s_a| <= 3.75 * 2^61 < 2^63 too).
// kWide: the 64-bit host's form (kWideHost below), which tests the low 30
// bits with a mask; the 32-bit core's form shifts them out, which sets the
// flags. Both give the same values; tests run both on the host.
template <bool kWide>
inline std::uint64_t AxisSum(const std::int32_t (&row)[3], std::uint64_t k, std::int32_t cx, std::int32_t cy,
                             std::int32_t cz) {
  const std::uint64_t p0 = static_cast<std::uint64_t>(std::int64_t{row[0]} * cx);
  const std::uint64_t p1 = static_cast<std::uint64_t>(std::int64_t{row[1]} * cy);
  const std::uint64_t p2 = static_cast<std::uint64_t>(std::int64_t{row[2]} * cz);
  const std::uint64_t v = k + p0 + p1 + p2;
  const bool tie = kWide ? (v & 0x3FFFFFFFu) == 0 : (static_cast<std::uint32_t>(v) << 2) == 0;
  if (!tie) [[likely]]
    return v;
  // A tie: half away from zero. s_a = V_a - K_a (|s_a| < 2^63: exact), not
  // the products again, so the common path stays one SMLAL chain.
  return static_cast<std::int64_t>(v - k) < 0 ? v - 1 : v;
}

// 0 <= V_a < 2^62 on every axis (the high words' top two bits).
inline bool OffsetsFit32(std::uint64_t vx, std::uint64_t vy, std::uint64_t vz) {
  return (static_cast<std::uint32_t>((vx | vy | vz) >> 32) >> 30) == 0;
}

// d_a = V_a >> 30 for 0 <= V_a < 2^62: a 32-bit word on a 32-bit core, a
// 64-bit one on a 64-bit host (no zero-extension before the multiply).
template <bool kWide>
using Offset = std::conditional_t<kWide, std::uint64_t, std::uint32_t>;
template <bool kWide>
inline Offset<kWide> Offset32(std::uint64_t v) {
  return static_cast<Offset<kWide>>(v >> kQ30Bits);
}

// floor(d / rho) as (d * m) >> (32 + shift_hi), with 2^(32 + shift_hi) >=
// extent * rho and m = ceil(2^(32 + shift_hi) / rho), extent = max(nx, ny,
// nz) * rho: d * m / 2^shift exceeds d / rho by less than d / 2^shift, so the
// floor is exact for d < extent, and it is never below floor(d / rho), so an
// index computed for any d >= extent is >= the dimension and reads as
// outside. Usable when m < 2^32 (maps up to about 2147 m across; larger ones
// take the plain path): then d < 2^32 makes d * m one 32x32->64 multiply, and
// the index is its high word shifted right by shift_hi.
// `culls` keeps the culled path's rule of before (m <= 2^32, with the least
// shift; the same m whenever that shift is >= 32, and below 2^32 otherwise),
// so that culling happens on exactly the same maps: m == 2^32 (rho a power
// of two on a map over 2147 m) culls, with members by the plain path.
struct Reciprocal {
  std::uint32_t m;
  std::uint32_t shift_hi;
  std::uint32_t shift;  // 32 + shift_hi
  bool usable;          // m < 2^32
  bool culls;           // m <= 2^32
};

// floor(d / rho) for d < extent (>= the dimension for larger d). A 64-bit
// host shifts the product once; a 32-bit core takes the high word (UMULL)
// and shifts that: the same value.
template <bool kWide>
inline std::uint32_t VoxelIndex32(const Reciprocal& inv, Offset<kWide> d) {
  if constexpr (kWide) {
    return static_cast<std::uint32_t>((d * inv.m) >> inv.shift);  // d < 2^32
  } else {
    return static_cast<std::uint32_t>((std::uint64_t{d} * inv.m) >> 32) >> inv.shift_hi;
  }
}

// Once per link pose, so without a loop over the shift or a 64-bit division:
// shift = max(32, ceil(log2(n * rho^2))), and m - 1 = floor((2^shift - 1) /
// rho) by long division in 8-bit digits (remainders below rho < 2^24).
template <bool kWide>
Reciprocal MakeReciprocal(const VoxelGridGeometry& g) {
  std::uint32_t n = g.nx;
  if (g.ny > n) n = g.ny;
  if (g.nz > n) n = g.nz;
  const std::uint32_t rho = static_cast<std::uint32_t>(g.voxel_um);
  if (rho == 0 || n == 0) return {0, 0, 32, false, false};     // a default view: no voxels, the plain path
  const std::uint64_t product = std::uint64_t{n} * rho * rho;  // in [1, 2^56) by the view's bounds
  const unsigned width = static_cast<unsigned>(std::bit_width(product - 1));  // 2^width >= product
  const std::uint32_t shift_hi = width > 32 ? width - 32 : 0;                 // <= 24
  const std::uint32_t shift = 32 + shift_hi;
  if constexpr (kWide) {  // a 64-bit host divides in one instruction
    const std::uint64_t m = (((std::uint64_t{1} << shift) - 1) / rho) + 1;
    constexpr std::uint64_t k2To32 = std::uint64_t{1} << 32;
    return {static_cast<std::uint32_t>(m), shift_hi, shift, m < k2To32, m <= k2To32};
  }
  // 2^shift - 1 = high * 2^32 + (2^32 - 1); m < 2^32 needs high < rho.
  const std::uint32_t high = (std::uint32_t{1} << shift_hi) - 1;
  if (high >= rho) return {0, shift_hi, shift, false, false};  // m > 2^32
  std::uint32_t rem = high;
  std::uint32_t q = 0;
  for (int digit = 0; digit < 4; ++digit) {  // four 8-bit digits of the low word, all ones
    rem = (rem << 8) | 0xFFu;                // rem < rho < 2^24 before the shift
    q = (q << 8) | (rem / rho);
    rem %= rho;
  }
  if (q == 0xFFFFFFFFu) return {0, shift_hi, shift, false, true};  // m == 2^32
  return {q + 1, shift_hi, shift, true, true};
}

// a - b saturated to int32, without a 64-bit subtraction.
inline std::int32_t SubSat32(std::int32_t a, std::int32_t b) {
  std::int32_t out;
  if (__builtin_sub_overflow(a, b, &out)) out = b < 0 ? fx::kInt32Max : fx::kInt32Min;
  return out;
}

// What the per-sphere fast path needs, once per link pose.
struct FastContext {
  FastLink f;
  Reciprocal inv;
  std::uint32_t nx, ny, nz;
  std::uint32_t stride_z;  // nx * ny
  const std::uint8_t* codes;
  std::int32_t step;
  std::int32_t minus_hd;
  const VoxelMapView* map;  // its bricks, read only within the band
  std::int32_t band_limit;  // coarse codes above it have no brick; -1 without bricks
  std::uint32_t rho;
  std::uint64_t v_limit[3];  // the 64-bit host's bound on V_a (VoxelOf); 0 on a 32-bit core
};

// min(n * rho, 2^32) * 2^30: below 2^62.
inline std::uint64_t OffsetLimit(std::uint32_t n, std::uint32_t rho) {
  const std::uint64_t extent = std::uint64_t{n} * rho;
  constexpr std::uint64_t k2To32 = std::uint64_t{1} << 32;
  return (extent < k2To32 ? extent : k2To32) << kQ30Bits;
}

template <bool kWide>
FastContext MakeContext(const VoxelMapView& map, const FastLink& f, const Reciprocal& inv) {
  const VoxelGridGeometry& g = map.geometry();
  const std::int32_t band_limit = map.has_bricks() ? std::int32_t{map.bricks().band_max_code} : -1;
  const std::uint32_t rho = static_cast<std::uint32_t>(g.voxel_um);
  return {f,
          inv,
          g.nx,
          g.ny,
          g.nz,
          std::uint32_t{g.nx} * g.ny,
          map.codes(),
          g.code_step_um,
          -map.half_diagonal_um(),
          &map,
          band_limit,
          rho,
          {kWide ? OffsetLimit(g.nx, rho) : 0, kWide ? OffsetLimit(g.ny, rho) : 0, kWide ? OffsetLimit(g.nz, rho) : 0}};
}

// The voxel (i, j, k) of offsets V (above); false when it lies outside the
// map. On a 64-bit host, V_a < min(n_a * rho, 2^32) * 2^30 <=> d_a < 2^32
// and d_a < n_a * rho <=> d_a < 2^32 and i_a < n_a (the reciprocal is exact
// below the extent and at least the dimension beyond it): the same test as
// the 32-bit core's, in three compares of V, with no index computed for a
// sphere outside.
template <bool kWide>
[[gnu::always_inline]] inline bool VoxelOf(const FastContext& x, std::uint64_t vx, std::uint64_t vy, std::uint64_t vz,
                                           std::uint32_t& i, std::uint32_t& j, std::uint32_t& k) {
  if constexpr (kWide) {
    if (vx >= x.v_limit[0] || vy >= x.v_limit[1] || vz >= x.v_limit[2]) return false;
    i = VoxelIndex32<kWide>(x.inv, Offset32<kWide>(vx));
    j = VoxelIndex32<kWide>(x.inv, Offset32<kWide>(vy));
    k = VoxelIndex32<kWide>(x.inv, Offset32<kWide>(vz));
    return true;
  } else {
    // The high words: all three offsets in [0, 2^32) (proof above).
    if (!OffsetsFit32(vx, vy, vz)) return false;
    i = VoxelIndex32<kWide>(x.inv, Offset32<kWide>(vx));
    j = VoxelIndex32<kWide>(x.inv, Offset32<kWide>(vy));
    k = VoxelIndex32<kWide>(x.inv, Offset32<kWide>(vz));
    return i < x.nx && j < x.ny && k < x.nz;
  }
}

// Spheres [begin, end) of a table by the fast path: calls sink(s, c) and
// folds the minimum into link_min; returns how many were outside the map
// (not read). code * step - hd lies in (-2^24, 2^28) (step <= 1 m, rho <=
// 10 m), so only the radius needs a saturating subtraction, and the value is
// SphereClearanceUm's exactly. The minimum is kept in a local: stores through
// the reference could alias the context and force reloads in the loop.
template <bool kWide, typename Sink>
[[gnu::always_inline]] inline std::uint32_t FastSpheres(const FastContext& x, const SphereUm* spheres,
                                                        std::uint32_t begin, std::uint32_t end,
                                                        std::int32_t& link_min_out, Sink& sink,
                                                        std::uint32_t& brick_reads) {
  std::int32_t link_min = link_min_out;
  Sink local_sink = sink;                        // a local the loop can keep in registers
  std::uint32_t outside = 0;                     // reads = spheres - outside: no counter on the common path
  std::uint32_t bricks = 0;                      // brick lookups, in a local for the same reason
  for (std::uint32_t s = begin; s < end; ++s) {  // bounded by the table, checked at load
    const SphereUm& sphere = spheres[s];
    const std::int32_t cx = sphere.centre_um.x, cy = sphere.centre_um.y, cz = sphere.centre_um.z;
    const std::uint64_t vx = AxisSum<kWide>(x.f.r[0], x.f.k[0], cx, cy, cz);
    const std::uint64_t vy = AxisSum<kWide>(x.f.r[1], x.f.k[1], cx, cy, cz);
    const std::uint64_t vz = AxisSum<kWide>(x.f.r[2], x.f.k[2], cx, cy, cz);
    std::int32_t c = kOutsideMapClearanceUm;
    bool read = false;
    std::uint32_t i = 0, j = 0, k = 0;
    if (VoxelOf<kWide>(x, vx, vy, vz, i, j, k)) {
      // PointClearanceUm, then SphereClearanceUm's radius.
      const std::uint8_t code = x.codes[k * x.stride_z + j * x.nx + i];
      std::int32_t point = std::int32_t{code} * x.step + x.minus_hd;
      if (std::int32_t{code} <= x.band_limit) [[unlikely]] {  // a surface near: the brick, if any
        // The offsets are below the extent (the index is inside): 32 bits.
        const std::uint32_t dx = static_cast<std::uint32_t>(Offset32<kWide>(vx)) - i * x.rho;
        const std::uint32_t dy = static_cast<std::uint32_t>(Offset32<kWide>(vy)) - j * x.rho;
        const std::uint32_t dz = static_cast<std::uint32_t>(Offset32<kWide>(vz)) - k * x.rho;
        point = x.map->FinePointUm(point, x.map->BrickOf(i, j, k), dx, dy, dz);
        ++bricks;
      }
      c = SubSat32(point, sphere.radius_um);
      read = true;
    }
    outside += read ? 0u : 1u;
    local_sink(s, c);
    link_min = c < link_min ? c : link_min;
  }
  link_min_out = link_min;
  brick_reads += bricks;
  return outside;
}

// Calls sink(s, clearance_um) for every sphere of the link and returns f_m.
template <bool kWide, typename Sink>
std::int32_t LinkClearance(const VoxelMapView& map, const LinkModel& link, const PoseUm& pose, WorkCounter& work,
                           Sink sink) {
  const FastLink f = PrepareLink(map, pose);
  const Reciprocal inv = MakeReciprocal<kWide>(map.geometry());
  if (!f.usable || !inv.usable) {
    std::int32_t link_min = fx::kInt32Max;
    for (std::uint32_t s = 0; s < link.sphere_count; ++s) {  // bounded by the table, checked at load
      const SphereUm& sphere = link.spheres[s];
      const std::int32_t c = SphereClearanceUm(map, Apply(pose, sphere.centre_um), sphere.radius_um, work);
      sink(s, c);
      link_min = fx::Min(link_min, c);
    }
    return link_min;
  }
  const FastContext x = MakeContext<kWide>(map, f, inv);
  std::int32_t link_min = fx::kInt32Max;
  const std::uint32_t outside =
      FastSpheres<kWide>(x, link.spheres, 0, link.sphere_count, link_min, sink, work.brick_reads);
  work.voxel_reads += link.sphere_count - outside;
  return link_min;
}

// The sink that marks spheres below a mark: the mark and the bit array by
// value, so that the loop keeps them in registers (stores through the bits
// could otherwise alias them and force reloads).
inline auto MarkBelow(std::int32_t mark_um, std::uint32_t* bits, std::uint32_t& count) {
  return [mark_um, bits, counter = &count](std::uint32_t s, std::int32_t c) {
    if (c < mark_um) {
      bits[s / 32] |= std::uint32_t{1} << (s % 32);
      ++*counter;
    }
  };
}

// The bodies of EvaluateLinkClearance, for either form of the fast path.
template <bool kWide>
std::int32_t LinkEntry(const VoxelMapView& map, const LinkModel& link, const PoseUm& pose, WorkCounter& work) {
  return LinkClearance<kWide>(map, link, pose, work, [](std::uint32_t, std::int32_t) {});
}

template <bool kWide>
std::int32_t LinkEntry(const VoxelMapView& map, const LinkModel& link, const PoseUm& pose, WorkCounter& work,
                       SphereMarks& marks) {
  std::uint32_t count = 0;
  const std::int32_t m = LinkClearance<kWide>(map, link, pose, work, MarkBelow(marks.below_um, marks.bits, count));
  marks.count += count;
  return m;
}

}  // namespace
// NOLINTEND(cert-dcl59-cpp,misc-definitions-in-headers)
}  // namespace core
