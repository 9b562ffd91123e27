// Buried utilities (pipes, cables, ducts): capsules, a segment a-b swept by
// a ball of radius r, kept exactly in the table image instead of in the
// voxel map. A utility strike is excavation's most common accident, so the
// filter treats utilities as sticky for every link, the slippery bucket
// included (core/filter/filter.cpp): nothing slides along a pipe. Kept out
// of the map, a utility is not a surface the slippery mask can slide on, and
// its clearance is exact instead of ρ√3/2 + δ conservative.
//
// Sphere against capsule, p a posed sphere centre (µm, world frame):
//   value = floor|p - q| - r_s - r_c - kCapsuleClosestSlackUm - kUtilityPoseSlackUm
// with q the segment's point nearest p, computed in integers:
//   s = clamp(floor(((p - a) · u) / 2^30), 0, L),   q = a + floor(u s / 2^30)
// where L = floor|b - a| and u is the unit direction in Q30, computed from
// b - a scaled up to at least 2^28 on its largest axis, so that
// |u / 2^30 - û| <= 1.5 * 2^-28. For |p - a| < 2^30 √3 and endpoints within
// kMaxUtilityCoordUm, s is within 13 µm of the exact clamped projection and
// q within 7 µm of the segment point at s, so |p - q| exceeds the exact
// distance to the segment by at most 20 µm (the distance along the segment
// is 1-Lipschitz in s): kCapsuleClosestSlackUm = 32 covers it. Further away
// (some |p_i - a_i| >= 2^30) the value is the triangle bound
// max_i |p_i - a_i| - L - 1 - r_s - r_c - slacks. kUtilityPoseSlackUm covers
// the fixed-point pose of one sphere (18 µm, self_clearance.hpp). So the
// value never exceeds the true distance between the sphere and the capsule.
//
// Culling: a pass first tests each capsule's box against the box of the
// whole manipulator's posed link bounds (compares only), then, per link, the
// capsule against the posed link bound, its cluster bounds, and only then
// the members (cluster_bounds.hpp: every posed member lies inside its posed
// bound), each with a square root only where it may lower its link's value
// (below T, and below the least value the pass found for the link so far). A bound whose value is at least T + kCapsuleCullMarginUm proves
// every member's value >= T (each value is within 2 * 32 + 8 µm of the exact
// distance, and a member's exact distance is at least its bound's), and
// stands for them: like the culled map passes, values are exact below T and
// lower bounds (at least T) above. Poses outside the rotation slack, and
// links without bounds, are evaluated sphere by sphere.
#pragma once

#include <cstdint>

#include "core/clearance/clearance.hpp"
#include "core/clearance/cluster_bounds.hpp"
#include "core/clearance/self_clearance.hpp"
#include "core/fixed/rotation.hpp"
#include "core/model/sphere_model.hpp"

namespace core {

inline constexpr std::uint32_t kMaxUtilityCapsules = 64;
inline constexpr std::int32_t kMaxUtilityCoordUm = 1 << 28;      // |x|, |y|, |z| <= 268 m, world frame
inline constexpr std::int32_t kMaxUtilityRadiusUm = 10'000'000;  // 10 m, protection zone included
inline constexpr std::int32_t kCapsuleClosestSlackUm = 32;
inline constexpr std::int32_t kUtilityPoseSlackUm = 25;
inline constexpr std::int32_t kCapsuleCullMarginUm = 2 * kCapsuleClosestSlackUm + 8;
inline constexpr std::uint8_t kNoUtility = 0xFF;

struct CapsuleUm {
  Vec3Um a_um;
  Vec3Um b_um;
  std::int32_t radius_um;
};

// Whether a capsule is within the ranges above: coordinates within
// ±kMaxUtilityCoordUm, 0 < radius <= kMaxUtilityRadiusUm.
bool CapsuleInRange(const CapsuleUm& c);

// A capsule with what every test needs, computed once at load time.
struct PreparedCapsule {
  CapsuleUm capsule;
  Vec3Um unit_q30;         // (b - a) / |b - a| in Q30; 0 for a point (a == b)
  std::int32_t length_um;  // floor|b - a|
  Vec3Um box_min_um;       // the capsule's axis-aligned box, radius included
  Vec3Um box_max_um;
};

// False, with `out` untouched, for a capsule out of range.
bool PrepareCapsule(const CapsuleUm& c, PreparedCapsule& out);

// The sphere (p, r) against the capsule: never above their true distance,
// at most 2 * kCapsuleClosestSlackUm + 1 below it near the capsule (see
// above), saturated to int32. The pose slack is not included.
std::int32_t SphereCapsuleClearanceUm(const Vec3Um& p, std::int32_t radius_um, const PreparedCapsule& c);

struct UtilitySet {
  PreparedCapsule capsule[kMaxUtilityCapsules];
  std::uint32_t count = 0;
};

struct UtilityClearance {
  std::int32_t link_um[kMaxLinks];  // per link, over every capsule; INT32_MAX without capsules
  std::int32_t min_um;              // over the links
  std::uint8_t capsule;             // the capsule of min_um; kNoUtility when no value is below INT32_MAX
};

// Every link posed by poses[0 .. model.LinkCount()) against every capsule
// of `set`. exact: every sphere against every capsule (T ignored); else
// culled with threshold exact_below_um, using the link bounds of `bounds`
// (BuildSelfBounds) and the model's clusters. work.utility_passes counts
// the pass (with capsules), work.capsule_tests the closest-point tests,
// work.capsule_values the members' roots, work.capsule_box_tests the box
// tests. Bounded by set.count box tests and
// set.count * (links + clusters + 2 spheres) capsule tests.
UtilityClearance EvaluateUtilityClearance(const ManipulatorModel& model, const ClusterBounds& clusters,
                                          const SelfScratch& bounds, const UtilitySet& set, const PoseUm* poses,
                                          std::int32_t exact_below_um, bool exact, WorkCounter& work);

}  // namespace core
