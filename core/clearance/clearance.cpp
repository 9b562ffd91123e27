#include "core/clearance/clearance.hpp"

#include "core/fixed/fixed_math.hpp"

namespace core {
namespace {

// The per-sphere work of EvaluateClearance is the inner loop of every check
// of the cycle, so it has a fast path that gives bit-identical results to
// SphereClearanceUm(map, Apply(pose, c), r) with fewer operations (issue 6,
// docs/performance.md):
//
//   s_a = row_a(R) . c                              (int64, exact)
//   q_a = round_half_away(s_a / 2^30)               = (s_a + 2^29 + (s_a >> 63)) >> 30
//   d_a = q_a + (t_a - o_a)                         (int64, no saturation)
//   inside <=> 0 <= d_a < n_a * rho on every axis;  voxel i_a = d_a / rho
//
// Apply() instead saturates q_a to int32 (Rotate) and then q_a + t_a to
// int32 (Add), and Locate() subtracts the origin o_a. Both agree when, per
// axis, with L = o_a and U = o_a + n_a * rho (|L|, |U| < 2^31 by the view's
// ±2000 m bound):
//   (1) every |R_ij| <= 1.25 * 2^30 (then |s_a| < 3.75 * 2^61: no overflow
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
struct FastLink {
  std::int64_t r[3][3];
  std::int64_t offset[3];  // t_a - o_a
  bool usable;
};

FastLink PrepareLink(const VoxelMapView& map, const PoseUm& pose) {
  FastLink f{};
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
    f.offset[a] = std::int64_t{translation[a]} - lo;
  }
  return f;
}

inline std::int64_t RoundQ30(std::int64_t s) { return (s + (std::int64_t{1} << 29) + (s >> 63)) >> kQ30Bits; }

// floor(d / rho) as (d * m) >> shift, with 2^shift >= extent * rho and
// m = ceil(2^shift / rho), extent = max(nx, ny, nz) * rho: d * m / 2^shift
// exceeds d / rho by less than d / 2^shift, so the floor is exact for
// d < extent, and it is never below floor(d / rho), so an index computed
// for any d >= extent is >= the dimension and reads as outside. Usable when
// (2^32 - 1) * m fits 64 bits: a multiply instead of three divisions.
struct Reciprocal {
  std::uint64_t m;
  unsigned shift;
  bool usable;
};

Reciprocal MakeReciprocal(const VoxelGridGeometry& g) {
  std::uint32_t n = g.nx;
  if (g.ny > n) n = g.ny;
  if (g.nz > n) n = g.nz;
  const std::uint64_t rho = static_cast<std::uint32_t>(g.voxel_um);
  const std::uint64_t product = std::uint64_t{n} * rho * rho;  // <= 4e9 * 1e7 < 2^56 by the view's bounds
  unsigned shift = 0;
  while (shift < 63 && (std::uint64_t{1} << shift) < product) ++shift;  // bounded: 63 steps
  const std::uint64_t m = ((std::uint64_t{1} << shift) + rho - 1) / rho;
  return {m, shift, m <= (std::uint64_t{1} << 32)};
}

// Calls sink(s, clearance_um) for every sphere of the link and returns f_m.
// The per-sphere value is computed in 64 bits and saturated only where it is
// used: saturation is monotone, so the minimum of saturated values is the
// saturated minimum.
template <typename Sink>
std::int32_t LinkClearance(const VoxelMapView& map, const LinkModel& link, const PoseUm& pose, WorkCounter& work,
                           Sink sink) {
  const FastLink f = PrepareLink(map, pose);
  const VoxelGridGeometry& g = map.geometry();
  const Reciprocal inv = MakeReciprocal(g);
  if (!f.usable || !inv.usable) {
    std::int32_t link_min = fx::kInt32Max;
    for (std::uint32_t s = 0; s < link.sphere_count; ++s) {  // bounded by the table, checked at load
      const SphereUm& sphere = link.spheres[s];
      const std::int32_t c = SphereClearanceUm(map, Apply(pose, sphere.centre_um), sphere.radius_um, work);
      sink(s, std::int64_t{c});
      link_min = fx::Min(link_min, c);
    }
    return link_min;
  }
  const std::size_t nx = g.nx, ny = g.ny, nz = g.nz;
  const std::uint8_t* codes = map.codes();
  const std::int64_t step = g.code_step_um;
  const std::int64_t hd = map.half_diagonal_um();
  std::int64_t link_min = fx::kInt32Max;
  std::uint32_t outside = 0;  // reads = spheres - outside: no counter on the common path
  for (std::uint32_t s = 0; s < link.sphere_count; ++s) {  // bounded by the table, checked at load
    const SphereUm& sphere = link.spheres[s];
    const std::int64_t cx = sphere.centre_um.x, cy = sphere.centre_um.y, cz = sphere.centre_um.z;
    const std::int64_t dx = RoundQ30(f.r[0][0] * cx + f.r[0][1] * cy + f.r[0][2] * cz) + f.offset[0];
    const std::int64_t dy = RoundQ30(f.r[1][0] * cx + f.r[1][1] * cy + f.r[1][2] * cz) + f.offset[1];
    const std::int64_t dz = RoundQ30(f.r[2][0] * cx + f.r[2][1] * cy + f.r[2][2] * cz) + f.offset[2];
    std::int64_t c = kOutsideMapClearanceUm;
    // Negative or >= 2^32 offsets are outside (the map spans < 2^32 µm).
    const std::size_t i = static_cast<std::size_t>((static_cast<std::uint64_t>(dx) * inv.m) >> inv.shift);
    const std::size_t j = static_cast<std::size_t>((static_cast<std::uint64_t>(dy) * inv.m) >> inv.shift);
    const std::size_t k = static_cast<std::size_t>((static_cast<std::uint64_t>(dz) * inv.m) >> inv.shift);
    if (((dx | dy | dz) >> 32) == 0 && i < nx && j < ny && k < nz) {
      // PointClearanceUm, then SphereClearanceUm's radius (saturated later).
      c = std::int64_t{codes[(k * ny + j) * nx + i]} * step - hd - sphere.radius_um;
    } else {
      ++outside;
    }
    sink(s, c);
    link_min = c < link_min ? c : link_min;
  }
  work.voxel_reads += link.sphere_count - outside;
  return fx::SaturateToInt32(link_min);
}

}  // namespace

std::int32_t EvaluateLinkClearance(const VoxelMapView& map, const LinkModel& link, const PoseUm& pose,
                                   WorkCounter& work, std::int32_t mark_below_um, std::uint32_t* below_bits,
                                   std::uint32_t* below_count) {
  if (below_bits == nullptr) return LinkClearance(map, link, pose, work, [](std::uint32_t, std::int64_t) {});
  std::uint32_t count = 0;
  const std::int32_t m = LinkClearance(map, link, pose, work, [&](std::uint32_t s, std::int64_t c) {
    if (fx::SaturateToInt32(c) < mark_below_um) {
      below_bits[s / 32] |= std::uint32_t{1} << (s % 32);
      ++count;
    }
  });
  if (below_count != nullptr) *below_count += count;
  return m;
}

void EvaluateClearance(const VoxelMapView& map, const ManipulatorModel& model, const PoseUm* poses,
                       ClearanceReport& out, WorkCounter& work) {
  out.manipulator_um = fx::kInt32Max;
  for (std::uint32_t l = 0; l < kMaxLinks; ++l) out.link_um[l] = fx::kInt32Max;
  const std::uint32_t links = model.link_count < kMaxLinks ? model.link_count : kMaxLinks;
  for (std::uint32_t l = 0; l < links; ++l) {
    const std::int32_t link_min =
        LinkClearance(map, model.links[l], poses[l], work, [](std::uint32_t, std::int64_t) {});
    out.link_um[l] = link_min;
    out.manipulator_um = fx::Min(out.manipulator_um, link_min);
  }
}

void EvaluateSphereClearances(const VoxelMapView& map, const ManipulatorModel& model, const PoseUm* poses,
                              std::int32_t* out_um, std::uint32_t out_capacity, WorkCounter& work) {
  std::uint32_t n = 0;
  const std::uint32_t links = model.link_count < kMaxLinks ? model.link_count : kMaxLinks;
  for (std::uint32_t l = 0; l < links && n < out_capacity; ++l) {
    LinkModel link = model.links[l];
    // Only as many spheres as fit: the rest are neither evaluated nor read.
    if (link.sphere_count > out_capacity - n) link.sphere_count = out_capacity - n;
    LinkClearance(map, link, poses[l], work,
                  [&](std::uint32_t s, std::int64_t c) { out_um[n + s] = fx::SaturateToInt32(c); });
    n += link.sphere_count;
  }
}

}  // namespace core
