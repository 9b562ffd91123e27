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

// What the per-sphere fast path needs, once per link pose. (LinkClearance
// keeps its own copy of the loop: sharing FastSpheres cost it 7 instructions
// per sphere on x86-64, register allocation.)
struct FastContext {
  FastLink f;
  Reciprocal inv;
  std::size_t nx, ny, nz;
  const std::uint8_t* codes;
  std::int64_t step;
  std::int64_t hd;
};

// Offsets of a posed link-frame point from the map origin (d_a above).
struct Offsets {
  std::int64_t x, y, z;
};

inline Offsets PoseOffsets(const FastLink& f, const Vec3Um& c_um) {
  const std::int64_t cx = c_um.x, cy = c_um.y, cz = c_um.z;
  return {RoundQ30(f.r[0][0] * cx + f.r[0][1] * cy + f.r[0][2] * cz) + f.offset[0],
          RoundQ30(f.r[1][0] * cx + f.r[1][1] * cy + f.r[1][2] * cz) + f.offset[1],
          RoundQ30(f.r[2][0] * cx + f.r[2][1] * cy + f.r[2][2] * cz) + f.offset[2]};
}

// Spheres [begin, end) of a table by the fast path: calls sink(s, c) and
// folds the minimum into link_min; returns how many were outside the map
// (not read). The per-sphere value is computed in 64 bits and saturated only
// where it is used: saturation is monotone, so the minimum of saturated
// values is the saturated minimum.
// The minimum is kept in a local: stores through the reference could alias
// the context and force reloads in the loop.
template <typename Sink>
inline std::uint32_t FastSpheres(const FastContext& x, const SphereUm* spheres, std::uint32_t begin,
                                 std::uint32_t end, std::int64_t& link_min_out, Sink& sink) {
  std::int64_t link_min = link_min_out;
  std::uint32_t outside = 0;  // reads = spheres - outside: no counter on the common path
  for (std::uint32_t s = begin; s < end; ++s) {  // bounded by the table, checked at load
    const SphereUm& sphere = spheres[s];
    const Offsets d = PoseOffsets(x.f, sphere.centre_um);
    std::int64_t c = kOutsideMapClearanceUm;
    // Negative or >= 2^32 offsets are outside (the map spans < 2^32 µm).
    const std::size_t i = static_cast<std::size_t>((static_cast<std::uint64_t>(d.x) * x.inv.m) >> x.inv.shift);
    const std::size_t j = static_cast<std::size_t>((static_cast<std::uint64_t>(d.y) * x.inv.m) >> x.inv.shift);
    const std::size_t k = static_cast<std::size_t>((static_cast<std::uint64_t>(d.z) * x.inv.m) >> x.inv.shift);
    if (((d.x | d.y | d.z) >> 32) == 0 && i < x.nx && j < x.ny && k < x.nz) {
      // PointClearanceUm, then SphereClearanceUm's radius (saturated later).
      c = std::int64_t{x.codes[(k * x.ny + j) * x.nx + i]} * x.step - x.hd - sphere.radius_um;
    } else {
      ++outside;
    }
    sink(s, c);
    link_min = c < link_min ? c : link_min;
  }
  link_min_out = link_min;
  return outside;
}

// Calls sink(s, clearance_um) for every sphere of the link and returns f_m.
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
  std::uint32_t outside = 0;
  for (std::uint32_t s = 0; s < link.sphere_count; ++s) {  // bounded by the table, checked at load
    const SphereUm& sphere = link.spheres[s];
    const Offsets d = PoseOffsets(f, sphere.centre_um);
    std::int64_t c = kOutsideMapClearanceUm;
    const std::size_t i = static_cast<std::size_t>((static_cast<std::uint64_t>(d.x) * inv.m) >> inv.shift);
    const std::size_t j = static_cast<std::size_t>((static_cast<std::uint64_t>(d.y) * inv.m) >> inv.shift);
    const std::size_t k = static_cast<std::size_t>((static_cast<std::uint64_t>(d.z) * inv.m) >> inv.shift);
    if (((d.x | d.y | d.z) >> 32) == 0 && i < nx && j < ny && k < nz) {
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

// ||R^T R||_inf <= 1 + 2^-20 (Q60), so the spectral norm of R is at most
// 1 + 2^-21: what the clusters' pose slack assumes. With |R_ij| <= 1.25 * 2^30
// (FastLink::usable) each |G_ij| < 4.7 * 2^60, and the row sum is checked
// after every term, so it stays below 6 * 2^60 < 2^63.
bool NormWithinClusterSlack(const FastLink& f) {
  constexpr std::int64_t kLimit = (std::int64_t{1} << 60) + (std::int64_t{1} << 40);
  for (int i = 0; i < 3; ++i) {
    std::int64_t row = 0;
    for (int j = 0; j < 3; ++j) {
      const std::int64_t g = f.r[0][i] * f.r[0][j] + f.r[1][i] * f.r[1][j] + f.r[2][i] * f.r[2][j];
      row += fx::Abs64(g);
      if (row > kLimit) return false;
    }
  }
  return true;
}

// The culled form of LinkClearance (clearance.hpp, "Cluster culling"): sink
// is called only for the members of clusters that are not culled. `bounds`
// holds ceil(sphere_count / kClusterSize) clusters.
template <typename Sink>
std::int32_t CulledLinkClearance(const VoxelMapView& map, const LinkModel& link, const SphereUm* bounds,
                                 std::uint32_t cluster_count, const PoseUm& pose, std::int64_t exact_below_um,
                                 WorkCounter& work, Sink sink) {
  const FastLink f = PrepareLink(map, pose);
  const VoxelGridGeometry& g = map.geometry();
  const Reciprocal inv = MakeReciprocal(g);
  if (!f.usable || !inv.usable || !NormWithinClusterSlack(f)) return LinkClearance(map, link, pose, work, sink);
  const FastContext x{f, inv, g.nx, g.ny, g.nz, map.codes(), g.code_step_um, map.half_diagonal_um()};
  const std::int64_t extent_x = std::int64_t{g.nx} * g.voxel_um;
  const std::int64_t extent_y = std::int64_t{g.ny} * g.voxel_um;
  const std::int64_t extent_z = std::int64_t{g.nz} * g.voxel_um;
  const std::int64_t cull_at = exact_below_um + 2 * x.hd + x.step + kCullSlackUm;
  std::int64_t link_min = fx::kInt32Max;
  std::uint32_t reads = 0;
  for (std::uint32_t b = 0; b < cluster_count; ++b) {  // bounded by kMaxClusters, checked at build
    const std::uint32_t begin = b * kClusterSize;
    const std::uint32_t end = begin + kClusterSize < link.sphere_count ? begin + kClusterSize : link.sphere_count;
    const Offsets d = PoseOffsets(f, bounds[b].centre_um);
    const std::int64_t rb = bounds[b].radius_um;
    // B inside the map on every axis: then so is every member's centre, and
    // the offsets are below 2^32, so the reciprocal index is exact.
    if (d.x >= rb && d.y >= rb && d.z >= rb && d.x + rb < extent_x && d.y + rb < extent_y && d.z + rb < extent_z) {
      const std::size_t i = static_cast<std::size_t>((static_cast<std::uint64_t>(d.x) * inv.m) >> inv.shift);
      const std::size_t j = static_cast<std::size_t>((static_cast<std::uint64_t>(d.y) * inv.m) >> inv.shift);
      const std::size_t k = static_cast<std::size_t>((static_cast<std::uint64_t>(d.z) * inv.m) >> inv.shift);
      ++reads;
      const std::int64_t fb = std::int64_t{x.codes[(k * x.ny + j) * x.nx + i]} * x.step - x.hd - rb;
      if (fb >= cull_at) {
        link_min = fb < link_min ? fb : link_min;
        continue;
      }
    }
    reads += (end - begin) - FastSpheres(x, link.spheres, begin, end, link_min, sink);
  }
  work.voxel_reads += reads;
  return fx::SaturateToInt32(link_min);
}

// The clusters of link l if they were built for exactly this link.
bool ClustersFor(const ClusterBounds& c, std::uint32_t l, const LinkModel& link) {
  return l < c.link_count && l < kMaxLinks && c.count[l] != 0 && c.spheres[l] == link.spheres &&
         c.sphere_count[l] == link.sphere_count;
}

// One cluster's bound (clearance.hpp): the centre is the middle of the
// members' box, clamped to the members' centres so it is an int32; false if
// the members are too far apart for the 64-bit norm or the bound too large.
bool BoundCluster(const SphereUm* members, std::uint32_t count, SphereUm& out) {
  // count >= 1: start from member 0.
  const std::int64_t c0[3] = {members[0].centre_um.x, members[0].centre_um.y, members[0].centre_um.z};
  std::int64_t lo[3] = {c0[0], c0[1], c0[2]}, hi[3] = {c0[0], c0[1], c0[2]};
  std::int64_t cmin[3] = {c0[0], c0[1], c0[2]}, cmax[3] = {c0[0], c0[1], c0[2]};
  for (std::uint32_t s = 0; s < count; ++s) {  // count <= kClusterSize
    const std::int64_t c[3] = {members[s].centre_um.x, members[s].centre_um.y, members[s].centre_um.z};
    const std::int64_t r = members[s].radius_um > 0 ? members[s].radius_um : 0;
    for (int a = 0; a < 3; ++a) {
      lo[a] = c[a] - r < lo[a] ? c[a] - r : lo[a];
      hi[a] = c[a] + r > hi[a] ? c[a] + r : hi[a];
      cmin[a] = c[a] < cmin[a] ? c[a] : cmin[a];
      cmax[a] = c[a] > cmax[a] ? c[a] : cmax[a];
    }
  }
  constexpr std::int64_t kMaxApartUm = std::int64_t{1} << 30;
  std::int32_t centre[3];
  for (int a = 0; a < 3; ++a) {
    if (cmax[a] - cmin[a] > kMaxApartUm) return false;
    std::int64_t m = (lo[a] + hi[a]) >> 1;  // floor; any point is correct, the middle is tight
    m = m < cmin[a] ? cmin[a] : (m > cmax[a] ? cmax[a] : m);
    centre[a] = static_cast<std::int32_t>(m);
  }
  std::int64_t radius = 0;
  for (std::uint32_t s = 0; s < count; ++s) {
    // |diff| <= 2^30 per axis: the squares sum below 2^62.
    const std::int64_t dx = std::int64_t{members[s].centre_um.x} - centre[0];
    const std::int64_t dy = std::int64_t{members[s].centre_um.y} - centre[1];
    const std::int64_t dz = std::int64_t{members[s].centre_um.z} - centre[2];
    const std::uint64_t sq = static_cast<std::uint64_t>(dx * dx + dy * dy + dz * dz);
    const std::int64_t reach = std::int64_t{fx::IsqrtCeil64(sq)} + (members[s].radius_um > 0 ? members[s].radius_um : 0);
    radius = reach > radius ? reach : radius;
  }
  radius += (radius >> 20) + 3;  // the pose slack
  if (radius >= (std::int64_t{1} << 30)) return false;
  out = {{centre[0], centre[1], centre[2]}, static_cast<std::int32_t>(radius)};
  return true;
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

std::uint32_t BuildClusterBounds(const ManipulatorModel& model, ClusterBounds& out) {
  std::uint32_t used = 0;
  out.link_count = model.link_count < kMaxLinks ? model.link_count : kMaxLinks;
  for (std::uint32_t l = 0; l < kMaxLinks; ++l) {
    out.first[l] = used;
    out.count[l] = 0;
    out.spheres[l] = nullptr;
    out.sphere_count[l] = 0;
    if (l >= out.link_count) continue;
    const LinkModel& link = model.links[l];
    const std::uint32_t n = (link.sphere_count / kClusterSize) + (link.sphere_count % kClusterSize != 0 ? 1 : 0);
    if (n == 0 || link.spheres == nullptr || n > kMaxClusters - used) continue;
    bool ok = true;
    for (std::uint32_t b = 0; b < n && ok; ++b) {  // n <= kMaxClusters
      const std::uint32_t begin = b * kClusterSize;
      const std::uint32_t left = link.sphere_count - begin;
      ok = BoundCluster(link.spheres + begin, left < kClusterSize ? left : kClusterSize, out.bound[used + b]);
    }
    if (!ok) continue;
    out.count[l] = n;
    out.spheres[l] = link.spheres;
    out.sphere_count[l] = link.sphere_count;
    used += n;
  }
  return used;
}

std::int32_t EvaluateLinkClearanceCulled(const VoxelMapView& map, const LinkModel& link,
                                         const ClusterBounds& clusters, std::uint32_t link_index,
                                         const PoseUm& pose, std::int32_t exact_below_um, WorkCounter& work,
                                         std::int32_t mark_below_um, std::uint32_t* below_bits,
                                         std::uint32_t* below_count) {
  if (!ClustersFor(clusters, link_index, link)) {
    return EvaluateLinkClearance(map, link, pose, work, mark_below_um, below_bits, below_count);
  }
  const SphereUm* bounds = clusters.bound + clusters.first[link_index];
  const std::uint32_t n = clusters.count[link_index];
  if (below_bits == nullptr) {
    return CulledLinkClearance(map, link, bounds, n, pose, exact_below_um, work, [](std::uint32_t, std::int64_t) {});
  }
  // Marking stays exact only below the threshold: raise it to the mark.
  const std::int32_t threshold = exact_below_um > mark_below_um ? exact_below_um : mark_below_um;
  std::uint32_t count = 0;
  const std::int32_t m =
      CulledLinkClearance(map, link, bounds, n, pose, threshold, work, [&](std::uint32_t s, std::int64_t c) {
        if (fx::SaturateToInt32(c) < mark_below_um) {
          below_bits[s / 32] |= std::uint32_t{1} << (s % 32);
          ++count;
        }
      });
  if (below_count != nullptr) *below_count += count;
  return m;
}

void EvaluateClearanceCulled(const VoxelMapView& map, const ManipulatorModel& model, const ClusterBounds& clusters,
                             const PoseUm* poses, std::int32_t exact_below_um, ClearanceReport& out,
                             WorkCounter& work) {
  out.manipulator_um = fx::kInt32Max;
  for (std::uint32_t l = 0; l < kMaxLinks; ++l) out.link_um[l] = fx::kInt32Max;
  const std::uint32_t links = model.link_count < kMaxLinks ? model.link_count : kMaxLinks;
  for (std::uint32_t l = 0; l < links; ++l) {
    const std::int32_t link_min =
        EvaluateLinkClearanceCulled(map, model.links[l], clusters, l, poses[l], exact_below_um, work);
    out.link_um[l] = link_min;
    out.manipulator_um = fx::Min(out.manipulator_um, link_min);
  }
}

}  // namespace core
