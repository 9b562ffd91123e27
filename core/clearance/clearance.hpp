// Conservative clearance of a point, a sphere, a link and the manipulator
// (method §2, Table 1), in micrometres.
//
//   f_p(p) = V(p) * δ - ceil(ρ√3/2), or, where a fine brick covers p (the
//            coarse code within the band), max of that and
//            V_f(p) * δ_f - ceil(ρ_f√3/2): both are lower bounds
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
//
// This header has the plain passes, every sphere read. Cluster culling is in
// cluster_bounds.hpp, the per-link memo in link_memo.hpp, and the cycle and
// the filter ask ClearanceEvaluator (evaluator.hpp), which holds all of them.
#pragma once

#include <cstdint>

#include "core/fixed/fixed_math.hpp"
#include "core/fixed/rotation.hpp"
#include "core/map/voxel_map.hpp"
#include "core/model/sphere_model.hpp"
#include "core/status.hpp"

namespace core {

// The clearance reported for a point outside the map: deeply in collision.
inline constexpr std::int32_t kOutsideMapClearanceUm = -(std::int32_t{1} << 30);

// The work-unit weights of the cycle's work budget (core/cycle/work_budget.hpp):
// upper bounds, in Cortex-M7 instructions measured in QEMU
// (tools/firmware_profile.sh, docs/cycle-budget.md "The work budget"), of
// each kind of work the clearance passes and the filter do.
inline constexpr std::uint32_t kWorkPerSphereRead =
    125;  // a sphere's voxel in a pass and its share of the link's set-up
// A brick lookup on top of its sphere's read (the index and the fine code):
// only the bucket's passes look them up (ClearanceEvaluator).
inline constexpr std::uint32_t kWorkPerBrickRead = 40;
inline constexpr std::uint32_t kWorkPerNeighbourRead =
    90;                                                // Λ, the normals, the band's faces: a located voxel's neighbour
inline constexpr std::uint32_t kWorkPerPose = 10000;   // one IK/FK evaluation of a candidate configuration
inline constexpr std::uint32_t kWorkPerPairTest = 40;  // one self-collision sphere-sphere test
// Utilities (utility_clearance.hpp): a pass's set-up (each link's pose
// checked and its bound posed), a capsule's box against the machine's, a
// closest point with a sphere-apart test (a bound or a member, posed), and
// the square root of a member's value on top of its test.
inline constexpr std::uint32_t kWorkPerUtilityPass = 3000;
inline constexpr std::uint32_t kWorkPerCapsuleBoxTest = 20;
inline constexpr std::uint32_t kWorkPerCapsuleTest = 400;
inline constexpr std::uint32_t kWorkPerCapsuleValue = 800;

// Counts voxel reads, so tests can prove the documented per-call bound, and
// the work the cycle's budget charges.
struct WorkCounter {
  std::uint32_t voxel_reads = 0;
  // Brick lookups (voxel_map.hpp): at most one per voxel read of a sphere,
  // only where the coarse code is within the band.
  std::uint32_t brick_reads = 0;
  std::uint32_t sphere_pair_tests = 0;  // self-collision (self_clearance.hpp): sphere-sphere tests, bounds included
  // Of voxel_reads, the reads of a located voxel's neighbours (Λ, the
  // normals, the band's faces): cheaper than a sphere's read.
  std::uint32_t neighbour_reads = 0;
  std::uint32_t poses = 0;              // candidate configurations evaluated (IK and FK)
  std::uint32_t utility_passes = 0;     // utilities: passes with at least one capsule
  std::uint32_t capsule_box_tests = 0;  // utilities: capsule boxes against the machine's box
  std::uint32_t capsule_tests = 0;      // utilities: bounds and spheres against capsules
  std::uint32_t capsule_values = 0;     // utilities: the square roots of members' values
  // The cycle's work budget, in work units: once the work reaches it, a
  // pass starts no further cluster or link, a loop over contact spheres no
  // further sphere, the filter no further pose, and `stopped` says that a
  // result is partial. A partial result decides nothing: its caller defers
  // (zero motion).
  std::uint64_t work_limit = ~std::uint64_t{0};
  bool stopped = false;

  // The work done so far, with `extra_sphere_reads` not yet counted.
  std::uint64_t Units(std::uint32_t extra_sphere_reads = 0) const {
    const std::uint64_t sphere_reads = std::uint64_t{voxel_reads} - neighbour_reads + extra_sphere_reads;
    return sphere_reads * kWorkPerSphereRead + std::uint64_t{brick_reads} * kWorkPerBrickRead +
           std::uint64_t{neighbour_reads} * kWorkPerNeighbourRead + std::uint64_t{poses} * kWorkPerPose +
           std::uint64_t{sphere_pair_tests} * kWorkPerPairTest + std::uint64_t{utility_passes} * kWorkPerUtilityPass +
           std::uint64_t{capsule_box_tests} * kWorkPerCapsuleBoxTest +
           std::uint64_t{capsule_tests} * kWorkPerCapsuleTest + std::uint64_t{capsule_values} * kWorkPerCapsuleValue;
  }
  // How many more reads of `units_each` fit the budget, as a cap on
  // voxel_reads: checked with one compare per cluster or contact sphere,
  // without the products of Units().
  std::uint32_t ReadCap(std::uint32_t units_each) const {
    const std::uint64_t done = Units();
    const std::uint64_t left = done < work_limit ? (work_limit - done) / units_each : 0;
    const std::uint64_t cap = std::uint64_t{voxel_reads} + left;
    return cap < 0xFFFFFFFFU ? static_cast<std::uint32_t>(cap) : 0xFFFFFFFFU;
  }
  // True, and `stopped` set, when voxel_reads plus `pending` reads not yet
  // counted reach a ReadCap.
  bool StopAtReadCap(std::uint32_t pending, std::uint32_t cap) {
    if (voxel_reads + pending >= cap) stopped = true;
    return stopped;
  }
  // True, and `stopped` set, when the budget allows no further unit of work
  // costing `next_units`.
  bool StopHere(std::uint64_t next_units = 0) {
    const std::uint64_t done = Units();
    if (done >= work_limit || next_units > work_limit - done) stopped = true;
    return stopped;
  }
};

// Runs `read_one(c)` for c in [0, count) while the budget allows a
// neighbourhood of `reads_each` neighbour reads more (WorkCounter), counting
// its reads as neighbour reads; sets work.stopped when it stops early.
template <typename F>
void ForNeighbourhoods(WorkCounter& work, std::uint32_t count, std::uint32_t reads_each, F read_one) {
  const std::uint32_t before = work.voxel_reads;
  const std::uint32_t cap = work.ReadCap(kWorkPerNeighbourRead);
  std::uint32_t c = 0;
  for (; c < count && work.voxel_reads < cap && cap - work.voxel_reads >= reads_each; ++c) read_one(c);
  work.neighbour_reads += work.voxel_reads - before;
  if (c < count) work.stopped = true;
}

inline std::int32_t PointClearanceUm(const VoxelMapView& map, const Vec3Um& p, WorkCounter& work) {
  VoxelIndex v{};
  if (!map.Locate(p, v)) return kOutsideMapClearanceUm;
  ++work.voxel_reads;
  // Offsets from the voxel's min corner, in [0, ρ): Locate checked p >= origin.
  const VoxelGridGeometry& g = map.geometry();
  const std::uint32_t rho = static_cast<std::uint32_t>(g.voxel_um);
  const auto local = [rho](std::int32_t p_a, std::int32_t o_a, std::uint32_t index) {
    return static_cast<std::uint32_t>(std::int64_t{p_a} - o_a) - index * rho;
  };
  return map.PointUm(map.CodeAt(v), v.i, v.j, v.k, local(p.x, g.origin_um.x, v.i), local(p.y, g.origin_um.y, v.j),
                     local(p.z, g.origin_um.z, v.k), work.brick_reads);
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
  // Self-collision (self_clearance.hpp): the minimum over the configured link
  // pairs and its pair's triangular index; INT32_MAX and 0xFF with none.
  std::int32_t self_um;
  std::uint8_t self_pair;
  // Utilities (utility_clearance.hpp), sticky for every link: the minimum
  // over the links and its capsule; INT32_MAX and 0xFF with none. Also
  // folded into link_um and manipulator_um, which cover every obstacle.
  std::int32_t utility_um;
  std::uint8_t utility_capsule;
};

// The marks a pass leaves on one link's spheres: bit s of bits[s / 32] is set
// for every sphere s whose clearance is below below_um, and their number is
// added to count. The caller clears the bits and sizes them for the link.
struct SphereMarks {
  std::int32_t below_um;
  std::uint32_t* bits;
  std::uint32_t count;
};

// The plain forms below read every sphere: they are what the culled passes
// (cluster_bounds.hpp) and the cycle's evaluator (evaluator.hpp) agree with,
// and what tools and tests call for exact values.
//
// f_m of one link posed by `pose`: the minimum over its spheres of exactly
// SphereClearanceUm(map, Apply(pose, centre), radius), INT32_MAX without
// spheres. Computed by a 32-bit fast path (fast_path.hpp has the proof of
// bit-identity): 32x32->64 multiply-accumulates, one 32x32->64 multiply per
// voxel index, no libgcc helper on a Cortex-M. Its range assumptions are
// checked per link pose, with the plain path as fallback: rotation entries
// within 1.25 * 2^30, the map inside int32 as seen from the translation, and
// a reciprocal of ρ below 2^32 (maps up to about 2147 m across).
std::int32_t EvaluateLinkClearance(const VoxelMapView& map, const LinkModel& link, const PoseUm& pose,
                                   WorkCounter& work);
// The same, marking the spheres below marks.below_um.
std::int32_t EvaluateLinkClearance(const VoxelMapView& map, const LinkModel& link, const PoseUm& pose,
                                   WorkCounter& work, SphereMarks& marks);

// Clearance of every link posed by poses[0 .. model.LinkCount()). One voxel
// read per sphere. Links without spheres report INT32_MAX.
void EvaluateClearance(const VoxelMapView& map, const ManipulatorModel& model, const PoseUm* poses,
                       ClearanceReport& out, WorkCounter& work);

// Per-sphere clearances, in model order (link 0's spheres first), for tools
// and tests that need more than the minima.
void EvaluateSphereClearances(const VoxelMapView& map, const ManipulatorModel& model, const PoseUm* poses,
                              std::int32_t* out_um, std::uint32_t out_capacity, WorkCounter& work);

// The voxel of every sphere s of the link whose bit is set in bits[s / 32],
// posed by `pose`, in sphere order, into out[0 .. located): exactly
// map.Locate(Apply(pose, centre)) per sphere, by the fast path of the
// clearance passes (the same proof). kOk when every marked sphere is
// located. Otherwise `located` counts those located before the failure (the
// rest are not): kOutOfRange at the first marked sphere outside the map,
// kResourceExhausted when more than `capacity` are marked.
Status LocateMarkedSpheres(const VoxelMapView& map, const LinkModel& link, const PoseUm& pose,
                           const std::uint32_t* bits, VoxelIndex* out, std::uint32_t capacity, std::uint32_t& located);

}  // namespace core
