// Conservative clearance of a point, a sphere, a link and the manipulator
// (method §2, Table 1), in micrometres.
//
//   f_p(p) = V(p) * δ - ceil(ρ√3/2)
//   f_s(s) = f_p(c) - r
//   f_m    = min over the link's spheres, f_r = min over links
//
// Why it is safe: V(p) * δ <= d(centre of p's voxel) by the map's contract,
// and d is 1-Lipschitz, so d(p) >= d(centre) - |p - centre| >= f_p(p).
// Error budget (how far below the true sphere-to-obstacle distance the value
// can be): ρ√3 + δ + 1 µm in the worst case. ρ√3/2 is the subtraction above;
// the centre-to-point offset can cost another ρ√3/2 when the nearest obstacle
// lies beyond the centre; δ is the code's rounding down. The sphere fit adds
// β on top, relative to the link's true surface. No piecewise-constant
// lookup can do better than ρ√3 in the worst case: d can change by the voxel
// diagonal ρ√3 inside one voxel, and a safe constant must sit at its minimum.
#pragma once

#include <cstdint>

#include "core/fixed/fixed_math.hpp"
#include "core/fixed/rotation.hpp"
#include "core/map/voxel_map.hpp"
#include "core/model/sphere_model.hpp"

namespace core {

// The clearance reported for a point outside the map: deeply in collision.
inline constexpr std::int32_t kOutsideMapClearanceUm = -(std::int32_t{1} << 30);

// Counts voxel reads, so tests can prove the documented per-call bound.
struct WorkCounter {
  std::uint32_t voxel_reads = 0;
};

inline std::int32_t PointClearanceUm(const VoxelMapView& map, const Vec3Um& p, WorkCounter& work) {
  VoxelIndex v{};
  if (!map.Locate(p, v)) return kOutsideMapClearanceUm;
  ++work.voxel_reads;
  return std::int32_t{map.CodeAt(v)} * map.geometry().code_step_um - map.half_diagonal_um();
}

inline std::int32_t SphereClearanceUm(const VoxelMapView& map, const Vec3Um& centre_world_um, std::int32_t radius_um,
                                      WorkCounter& work) {
  const std::int32_t point = PointClearanceUm(map, centre_world_um, work);
  if (point == kOutsideMapClearanceUm) return kOutsideMapClearanceUm;
  // Saturating: the radius is any int32 here (tables cap it at 5 m, callers
  // need not), and a plain subtraction could overflow.
  return fx::SubSat(point, radius_um);
}

struct ClearanceReport {
  std::int32_t manipulator_um;      // f_r
  std::int32_t link_um[kMaxLinks];  // f_m per link
};

// f_m of one link posed by `pose`: the minimum over its spheres of exactly
// SphereClearanceUm(map, Apply(pose, centre), radius), INT32_MAX without
// spheres. Computed by a 32-bit fast path (clearance.cpp has the proof of
// bit-identity): 32x32->64 multiply-accumulates, one 32x32->64 multiply per
// voxel index, no libgcc helper on a Cortex-M. Its range assumptions are
// checked per link pose, with the plain path as fallback: rotation entries
// within 1.25 * 2^30, the map inside int32 as seen from the translation, and
// a reciprocal of ρ below 2^32 (maps up to about 2147 m across). With below_bits, also sets bit s of below_bits[s / 32] for every
// sphere s whose clearance is below mark_below_um (the caller clears the bits
// and sizes them for the link) and adds their number to *below_count.
std::int32_t EvaluateLinkClearance(const VoxelMapView& map, const LinkModel& link, const PoseUm& pose,
                                   WorkCounter& work, std::int32_t mark_below_um = fx::kInt32Min,
                                   std::uint32_t* below_bits = nullptr, std::uint32_t* below_count = nullptr);

// Clearance of every link posed by poses[0 .. link_count). One voxel read per
// sphere. Links without spheres report INT32_MAX.
void EvaluateClearance(const VoxelMapView& map, const ManipulatorModel& model, const PoseUm* poses,
                       ClearanceReport& out, WorkCounter& work);

// The voxel of every sphere s of the link whose bit is set in
// bits[s / 32], posed by `pose`, in sphere order, into out[0 .. count):
// exactly map.Locate(Apply(pose, centre)) per sphere, by the fast path of
// the clearance passes (the same proof). Returns false, at the first marked
// sphere outside the map, with *count the spheres located before it. At most
// `capacity` are written; the rest are not located (false).
bool LocateMarkedSpheres(const VoxelMapView& map, const LinkModel& link, const PoseUm& pose, const std::uint32_t* bits,
                         VoxelIndex* out, std::uint32_t capacity, std::uint32_t* count);

// Per-sphere clearances, in model order (link 0's spheres first), for tools
// and tests that need more than the minima.
void EvaluateSphereClearances(const VoxelMapView& map, const ManipulatorModel& model, const PoseUm* poses,
                              std::int32_t* out_um, std::uint32_t out_capacity, WorkCounter& work);

// ---------------------------------------------------------------------------
// Cluster culling, because lookups are the cycle's cost. Most spheres are metres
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
//      path's decision. Spheres whose exact value is below mark_below_um are
//      marked exactly as by EvaluateLinkClearance (culled members are >= T
//      and are not marked); T is raised to mark_below_um if it is lower.
// On a map with codes below the floor (allowed by the contract) (a) still
// holds, (b) may not: v may then exceed a per-sphere value below T, and stays
// a safe lower bound of the true distance.
//
// Work: one voxel read per cluster (a voxel read is a voxel read) plus one
// per member of every cluster not culled: at most spheres + clusters per pass
// (ClusterCount), fewer whenever a cluster is culled. Links whose clusters do
// not match the model, or poses the fast path cannot take, are evaluated
// exactly, without culling.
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
  for (std::uint32_t l = 0; l < model.link_count && l < kMaxLinks; ++l) {
    n += (model.links[l].sphere_count + (kClusterSize - 1)) / kClusterSize;
  }
  return n;
}

// Builds the bounds of every link at load time: bounded loops, no heap. A
// link whose clusters would not fit (more than kMaxClusters in total, member
// coordinates more than 2^30 µm apart, a bound radius of 2^30 µm or more)
// gets count 0 and is evaluated exactly. Returns the number of clusters built.
std::uint32_t BuildClusterBounds(const ManipulatorModel& model, ClusterBounds& out);

// f_m of link `link_index` of the model the bounds were built for, culled
// with threshold exact_below_um (see above), marking like EvaluateLinkClearance.
std::int32_t EvaluateLinkClearanceCulled(const VoxelMapView& map, const LinkModel& link, const ClusterBounds& clusters,
                                         std::uint32_t link_index, const PoseUm& pose, std::int32_t exact_below_um,
                                         WorkCounter& work, std::int32_t mark_below_um = fx::kInt32Min,
                                         std::uint32_t* below_bits = nullptr, std::uint32_t* below_count = nullptr);

// The last culled value of each link, with the pose and threshold it was
// computed for. A culled link value is a pure function of (map, link, pose,
// threshold), so a link whose pose has not changed (the tracks, always; the
// house and the rest when the joints before them hold) costs no reads: the
// same value, bit for bit. Lives as long as the map and the model (the
// controller's state); Clear() when either changes.
struct LinkClearanceMemo {
  struct Entry {
    PoseUm pose;
    std::int32_t exact_below_um;
    std::int32_t value_um;
    bool valid;
  };
  Entry link[kMaxLinks];

  void Clear() {
    for (auto& e : link) e.valid = false;
  }
};

// EvaluateClearance, culled per link with threshold exact_below_um; with a
// memo, links at their memorised pose and threshold are not read again.
void EvaluateClearanceCulled(const VoxelMapView& map, const ManipulatorModel& model, const ClusterBounds& clusters,
                             const PoseUm* poses, std::int32_t exact_below_um, ClearanceReport& out, WorkCounter& work,
                             LinkClearanceMemo* memo = nullptr);

// EvaluateLinkClearanceCulled without marks, through the memo.
std::int32_t EvaluateLinkClearanceMemo(const VoxelMapView& map, const LinkModel& link, const ClusterBounds& clusters,
                                       std::uint32_t link_index, const PoseUm& pose, std::int32_t exact_below_um,
                                       WorkCounter& work, LinkClearanceMemo& memo);

namespace detail {
// The 32-bit core's form of the fast path, run on any host (on a 32-bit core
// these are the functions above): for tests of the Cortex-M arithmetic under
// the host's sanitizers. Same contracts as EvaluateLinkClearance and
// EvaluateLinkClearanceCulled.
std::int32_t EvaluateLinkClearanceNarrow(const VoxelMapView& map, const LinkModel& link, const PoseUm& pose,
                                         WorkCounter& work, std::int32_t mark_below_um = fx::kInt32Min,
                                         std::uint32_t* below_bits = nullptr, std::uint32_t* below_count = nullptr);
std::int32_t EvaluateLinkClearanceCulledNarrow(const VoxelMapView& map, const LinkModel& link,
                                               const ClusterBounds& clusters, std::uint32_t link_index,
                                               const PoseUm& pose, std::int32_t exact_below_um, WorkCounter& work,
                                               std::int32_t mark_below_um = fx::kInt32Min,
                                               std::uint32_t* below_bits = nullptr,
                                               std::uint32_t* below_count = nullptr);
}  // namespace detail

}  // namespace core
