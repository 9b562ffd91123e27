// Cluster culling of the clearance passes (the plain forms are in
// clearance.hpp): bounds built once per model, and the culled per-link pass.
//
// Culling, because lookups are the cycle's cost. Most spheres are metres
// from any obstacle; one lookup on a bounding sphere B of 16 of them can show
// that none of them is near the threshold T, and then their 16 lookups are
// skipped.
//
// Clusters: the spheres of a link in groups of kClusterSize consecutive
// spheres (the last group may be shorter). The table tools order each link's
// spheres so that consecutive spheres are close (tools/tables/sphere_order);
// any order is correct, a scattered one is only slower. B = (c_B, R_B) in the
// link frame, built at load time with
//   R_B >= ceil|c_s - c_B| + max(r_s, 0) + (that >> 20) + 3   for each member s
// (NormCeil, integers), the last two terms covering the pose: for a link pose
// whose rotation has spectral norm <= 1 + 2^-21 (checked per pose through
// ||R^T R||_inf <= 1 + 2^-20; any rotation this code composes passes), the
// posed centres p = round(R c) + t satisfy
//   |p_s - p_B| <= (1 + 2^-21) |c_s - c_B| + √3   (0.5 µm rounding per axis, twice)
// so |p_s - p_B| + max(r_s, 0) < R_B.
//
// Culled evaluation with threshold T ("exact below T"). Per cluster,
//   f(B) = V(p_B) * δ - hd - R_B              (hd = ceil(ρ√3/2), as a sphere)
// and the cluster is culled, f(B) standing for its members, when B lies
// inside the map on every axis and
//   f(B) >= T + 2 hd + δ + kCullSlackUm.
// What the reported link value v then guarantees:
//  (a) On any map that keeps the VoxelMapView contract, v <= the true
//      distance of every sphere: d(p_s) - r_s >= d(p_B) - R_B
//      >= V(p_B) δ - hd - R_B = f(B) (d is 1-Lipschitz, B contains the
//      member, and p_B is within hd of its voxel centre). Culling is never
//      less safe than the per-sphere value; members lie inside the map.
//  (b) On "refined" maps, whose unsaturated codes are the exact floor of the
//      centre distance up to a few µm (code * δ > d(centre) - δ - 4 µm: what
//      tools/site writes with its default full refinement, 1 µm safety), every
//      culled member's exact per-sphere value e_s = V(p_s) δ - hd - r_s is
//      >= T:
//        unsaturated: e_s > d(centre of p_s's voxel) - δ - 4 - hd - r_s
//                         >= d(p_s) - 2 hd - δ - 4 - r_s
//                         >= d(p_B) - R_B - 2 hd - δ - 4
//                         >= f(B) - 2 hd - δ - kCullSlackUm >= T;
//        saturated:   e_s = 255 δ - hd - r_s > V(p_B) δ - hd - R_B = f(B) >= T.
//      So v < T implies v == the exact per-sphere minimum (the culled values
//      are all >= T), and v >= T implies the exact minimum >= T: every
//      decision that compares the value with a threshold <= T is the exact
//      path's decision. Spheres whose exact value is below marks.below_um are
//      marked exactly as by EvaluateLinkClearance (culled members are >= T
//      and are not marked); T is raised to marks.below_um if it is lower.
// On a map with codes below the floor (allowed by the contract) (a) still
// holds, (b) may not: v may then exceed a per-sphere value below T, and stays
// a safe lower bound of the true distance.
//
// Work: one voxel read per cluster (a voxel read is a voxel read) plus one
// per member of every cluster not culled: at most spheres + clusters per pass
// (ClusterCount), fewer whenever a cluster is culled. Links whose clusters do
// not match the model, or poses the fast path cannot take, are evaluated
// exactly, without culling.
#pragma once

#include <cstdint>

#include "core/clearance/clearance.hpp"
#include "core/fixed/rotation.hpp"
#include "core/map/voxel_map.hpp"
#include "core/model/sphere_model.hpp"

namespace core {

inline constexpr std::uint32_t kClusterSize = 16;
inline constexpr std::int32_t kCullSlackUm = 4;
// Each link's last group may be short: sum ceil(n_l / 16) <= N / 16 + links.
inline constexpr std::uint32_t kMaxClusters = kMaxSpheres / kClusterSize + kMaxLinks;

struct ClusterBounds {
  SphereUm bound[kMaxClusters];        // B per cluster, link frame
  std::uint32_t first[kMaxLinks];      // link l's clusters: bound[first[l] .. first[l] + count[l])
  std::uint32_t count[kMaxLinks];      // 0: the link is evaluated exactly
  const SphereUm* spheres[kMaxLinks];  // the sphere table they were built for
  std::uint32_t sphere_count[kMaxLinks];
  std::uint32_t link_count;
};

// Number of clusters of a model (per link ceil(n / kClusterSize)): the extra
// reads a culled pass may need at most.
constexpr std::uint32_t ClusterCount(const ManipulatorModel& model) {
  std::uint32_t n = 0;
  for (std::uint32_t l = 0; l < model.LinkCount(); ++l) {
    n += (model.links[l].sphere_count + (kClusterSize - 1)) / kClusterSize;
  }
  return n;
}

// The bound of members[0 .. count) as one cluster's (the rule above, pose
// slack included): false for count 0, members more than 2^30 µm apart or a
// radius of 2^30 µm or more. Also bounds a link's cluster bounds
// (self_clearance.hpp).
bool BoundSphereSet(const SphereUm* members, std::uint32_t count, SphereUm& out);

// Builds the bounds of every link at load time: bounded loops, no heap. A
// link whose clusters would not fit (more than kMaxClusters in total, member
// coordinates more than 2^30 µm apart, a bound radius of 2^30 µm or more)
// gets count 0 and is evaluated exactly. Returns the number of clusters built.
std::uint32_t BuildClusterBounds(const ManipulatorModel& model, ClusterBounds& out);

// f_m of link `link_index` of the model the bounds were built for, culled
// with threshold exact_below_um (see above). Links the bounds do not cover
// (another sphere table, an index beyond them, count 0) are evaluated by
// EvaluateLinkClearance, exactly.
std::int32_t EvaluateLinkClearanceCulled(const VoxelMapView& map, const LinkModel& link, const ClusterBounds& clusters,
                                         std::uint32_t link_index, const PoseUm& pose, std::int32_t exact_below_um,
                                         WorkCounter& work);
// The same, marking like EvaluateLinkClearance (the threshold raised to the mark).
std::int32_t EvaluateLinkClearanceCulled(const VoxelMapView& map, const LinkModel& link, const ClusterBounds& clusters,
                                         std::uint32_t link_index, const PoseUm& pose, std::int32_t exact_below_um,
                                         WorkCounter& work, SphereMarks& marks);

}  // namespace core
