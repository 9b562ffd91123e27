// The culled form of the fast path (cluster_bounds.hpp, "Cluster culling"),
// for cluster_bounds.cpp and the tests of the 32-bit form: not a public
// header, in an unnamed namespace for the reason fast_path.hpp gives.
#pragma once

#include <cstdint>

#include "core/clearance/cluster_bounds.hpp"
#include "core/clearance/fast_path.hpp"
#include "core/fixed/fixed_math.hpp"

namespace core {
// NOLINTBEGIN(cert-dcl59-cpp,misc-definitions-in-headers): private header: internal linkage on purpose, as fast_path.hpp
namespace {

// ||R^T R||_inf <= 1 + 2^-20 (Q60), so the spectral norm of R is at most
// 1 + 2^-21: what the clusters' pose slack assumes. With |R_ij| <= 1.25 * 2^30
// (FastLink::usable) each |G_ij| < 4.7 * 2^60, and the row sum is checked
// after every term, so it stays below 6 * 2^60 < 2^63.
[[maybe_unused]] bool NormWithinClusterSlack(const FastLink& f) {
  constexpr std::int64_t kLimit = (std::int64_t{1} << 60) + (std::int64_t{1} << 40);
  for (int i = 0; i < 3; ++i) {
    std::int64_t row = 0;
    for (int j = 0; j < 3; ++j) {
      const std::int64_t g = std::int64_t{f.r[0][i]} * f.r[0][j] + std::int64_t{f.r[1][i]} * f.r[1][j] +
                             std::int64_t{f.r[2][i]} * f.r[2][j];
      row += fx::Abs64(g);
      if (row > kLimit) return false;
    }
  }
  return true;
}

// A cluster's bounding sphere B from the voxel at its centre, when B lies
// inside the map on every axis (then so does every member's centre, and the
// offsets are in [0, 2^32), so the reciprocal index is exact): true with
// *bound_um set, after one voxel read; false when B is not inside. Inlined:
// called once per cluster, passing its arguments cost as much as its body.
template <bool kWide>
[[gnu::always_inline]] inline bool ClusterBoundClearance(const FastContext& x, const FastLink& f,
                                                         const VoxelGridGeometry& g, const std::int64_t (&extent_um)[3],
                                                         const SphereUm& bound, std::int32_t& bound_um) {
  const std::int32_t cx = bound.centre_um.x, cy = bound.centre_um.y, cz = bound.centre_um.z;
  const std::uint64_t vx = AxisSum<kWide>(f.r[0], f.k[0], cx, cy, cz);
  const std::uint64_t vy = AxisSum<kWide>(f.r[1], f.k[1], cx, cy, cz);
  const std::uint64_t vz = AxisSum<kWide>(f.r[2], f.k[2], cx, cy, cz);
  const std::int32_t rb = bound.radius_um;  // in [0, 2^30) as built; any rb >= 0 is handled alike
  // A 64-bit host has V_a >> 30 in full (below 2^34): at or above 2^32 it
  // fails the extent test below (extent < 2^32), so it needs no fit test.
  if (!kWide && !OffsetsFit32(vx, vy, vz)) return false;
  const std::int64_t dx = static_cast<std::int64_t>(Offset32<kWide>(vx));
  const std::int64_t dy = static_cast<std::int64_t>(Offset32<kWide>(vy));
  const std::int64_t dz = static_cast<std::int64_t>(Offset32<kWide>(vz));
  if (dx < rb || dy < rb || dz < rb || dx + rb >= extent_um[0] || dy + rb >= extent_um[1] || dz + rb >= extent_um[2]) {
    return false;
  }
  // 32-bit divisions, exact (and one per cluster): no reciprocal needed.
  const std::uint32_t rho = static_cast<std::uint32_t>(g.voxel_um);
  const std::uint32_t i = static_cast<std::uint32_t>(dx) / rho, j = static_cast<std::uint32_t>(dy) / rho,
                      k = static_cast<std::uint32_t>(dz) / rho;
  // Saturated like the sphere values: the minimum and the comparison
  // (cull_at > INT32_MIN) are those of the unsaturated value.
  const std::int32_t point = std::int32_t{x.codes[k * x.stride_z + j * x.nx + i]} * x.step + x.minus_hd;
  bound_um = SubSat32(point, rb);
  return true;
}

// The culled form of LinkClearance (cluster_bounds.hpp, "Cluster culling"): sink
// is called only for the members of clusters that are not culled. `bounds`
// holds ceil(sphere_count / kClusterSize) clusters.
template <bool kWide, typename Sink>
std::int32_t CulledLinkClearance(const VoxelMapView& map, const LinkModel& link, const SphereUm* bounds,
                                 std::uint32_t cluster_count, const PoseUm& pose, std::int32_t exact_below_um,
                                 WorkCounter& work, Sink sink) {
  const FastLink f = PrepareLink(map, pose);
  const VoxelGridGeometry& g = map.geometry();
  const Reciprocal inv = MakeReciprocal<kWide>(g);
  if (!f.usable || !inv.culls || !NormWithinClusterSlack(f)) return LinkClearance<kWide>(map, link, pose, work, sink);
  const FastContext x = MakeContext<kWide>(map, f, inv);
  const std::int64_t extent_um[3] = {std::int64_t{g.nx} * g.voxel_um, std::int64_t{g.ny} * g.voxel_um,
                                     std::int64_t{g.nz} * g.voxel_um};
  // T + 2 hd + δ + slack, clamped to int32: f(B) < 2^28 never reaches a
  // larger threshold, so clamping keeps every decision.
  const std::int64_t hd = map.half_diagonal_um();
  const std::int32_t cull_at = fx::SaturateToInt32(std::int64_t{exact_below_um} + 2 * hd + x.step + kCullSlackUm);
  std::int32_t link_min = fx::kInt32Max;
  std::uint32_t reads = 0;
  // The cycle's work budget; with bricks each read may add a brick lookup.
  const std::uint32_t read_cap = work.ReadCap(kWorkPerSphereRead + (map.has_bricks() ? kWorkPerBrickRead : 0));
  for (std::uint32_t b = 0; b < cluster_count; ++b) {  // bounded by kMaxClusters, checked at build
    if (work.StopAtReadCap(reads, read_cap)) break;    // a partial link decides nothing (WorkCounter)
    const std::uint32_t begin = b * kClusterSize;
    const std::uint32_t end = begin + kClusterSize < link.sphere_count ? begin + kClusterSize : link.sphere_count;
    std::int32_t fb = 0;
    if (ClusterBoundClearance<kWide>(x, f, g, extent_um, bounds[b], fb)) {
      ++reads;
      if (fb >= cull_at) {
        link_min = fb < link_min ? fb : link_min;
        continue;
      }
    }
    if (inv.usable) {
      reads += (end - begin) - FastSpheres<kWide>(x, link.spheres, begin, end, link_min, sink, work.brick_reads);
      continue;
    }
    for (std::uint32_t s = begin; s < end; ++s) {  // m == 2^32: the plain path, same values
      const SphereUm& sphere = link.spheres[s];
      const std::int32_t c = SphereClearanceUm(map, Apply(pose, sphere.centre_um), sphere.radius_um, work);
      sink(s, c);
      link_min = fx::Min(link_min, c);
    }
  }
  work.voxel_reads += reads;
  return link_min;
}

// The clusters of link l if they were built for exactly this link.
[[maybe_unused]] bool ClustersFor(const ClusterBounds& c, std::uint32_t l, const LinkModel& link) {
  return l < c.link_count && l < kMaxLinks && c.count[l] != 0 && c.spheres[l] == link.spheres &&
         c.sphere_count[l] == link.sphere_count;
}

// The bodies of EvaluateLinkClearanceCulled, for either form of the fast path.
template <bool kWide>
std::int32_t CulledEntry(const VoxelMapView& map, const LinkModel& link, const ClusterBounds& clusters,
                         std::uint32_t link_index, const PoseUm& pose, std::int32_t exact_below_um, WorkCounter& work) {
  if (!ClustersFor(clusters, link_index, link)) return LinkEntry<kWide>(map, link, pose, work);
  return CulledLinkClearance<kWide>(map, link, clusters.bound + clusters.first[link_index], clusters.count[link_index],
                                    pose, exact_below_um, work, [](std::uint32_t, std::int32_t) {});
}

template <bool kWide>
std::int32_t CulledEntry(const VoxelMapView& map, const LinkModel& link, const ClusterBounds& clusters,
                         std::uint32_t link_index, const PoseUm& pose, std::int32_t exact_below_um, WorkCounter& work,
                         SphereMarks& marks) {
  if (!ClustersFor(clusters, link_index, link)) return LinkEntry<kWide>(map, link, pose, work, marks);
  // Marking stays exact only below the threshold: raise it to the mark.
  const std::int32_t threshold = exact_below_um > marks.below_um ? exact_below_um : marks.below_um;
  std::uint32_t count = 0;
  const std::int32_t m =
      CulledLinkClearance<kWide>(map, link, clusters.bound + clusters.first[link_index], clusters.count[link_index],
                                 pose, threshold, work, MarkBelow(marks.below_um, marks.bits, count));
  marks.count += count;
  return m;
}

}  // namespace
// NOLINTEND(cert-dcl59-cpp,misc-definitions-in-headers)
}  // namespace core
