// Self-collision: the clearance between the spheres of two links of the
// manipulator itself (the bucket against the house and the tracks, the stick
// against the tracks), for a configured set of link pairs.
//
// Sphere against sphere, posed by the links' poses p = Apply(pose, c):
//   clearance = floor(|p_a - p_b|) - r_a - r_b - kSelfPoseSlackUm
// in integers (SphereSphereClearanceUm has the ranges). The slack covers the
// fixed-point poses against the true ones: FK positions are within 4 µm +
// 1e-8 relative (core/kinematics), a rotated centre within √3 (0.5 µm +
// 7e-8 |c|) (core/fixed/rotation.hpp); for centres within 87 m of their link
// origin and links within 161 m of the world's (what the tables accept) each
// posed centre is within 5.7 + 11.4 < 18 µm of the true one, so a pair's
// distance within 36 µm; 50 µm is used.
//
// Culling with the model's cluster bounds (cluster_bounds.hpp): every posed
// member sphere lies inside its posed cluster bound, every posed bound inside
// its link's bound (built the same way from the cluster bounds, with the same
// pose slack), so two bounds at least r_A + r_B + T + slack apart prove that
// every member pair is at least T clear. Such spheres report the larger of T
// and a coarse bound of their distance, max(|d|_inf, |d|_1 / √3), no square
// root: like the culled environment passes, the value is exact below T and a
// lower bound (at least T) otherwise. Within a pass the threshold falls to the
// least value found so far: what cannot lower the minimum is skipped, and a
// square root is taken only for a member pair that does. The proof needs the
// poses' spectral norm <= 1 + 2^-21 (checked per pose); links or poses that
// fail it are evaluated without culling.
//
// Link pairs (a, b), a < b < kMaxLinks, are numbered in triangular order:
// (0,1) = 0, (0,2) = 1, ... (0,7) = 6, (1,2) = 7, ... (6,7) = 27. A set of
// pairs is a u32 mask, bit LinkPairIndex(a, b) per pair.
#pragma once

#include <cstdint>

#include "core/clearance/clearance.hpp"
#include "core/clearance/cluster_bounds.hpp"
#include "core/fixed/rotation.hpp"
#include "core/model/sphere_model.hpp"

namespace core {

inline constexpr std::uint32_t kMaxLinkPairs = kMaxLinks * (kMaxLinks - 1) / 2;  // 28
inline constexpr std::uint8_t kNoSelfPair = 0xFF;                                // no pair configured
inline constexpr std::int32_t kSelfPoseSlackUm = 50;

// Index of the pair (a, b), a < b < kMaxLinks, in triangular order.
constexpr std::uint32_t LinkPairIndex(std::uint32_t a, std::uint32_t b) {
  return a * (2 * kMaxLinks - a - 1) / 2 + (b - a - 1);
}
constexpr std::uint32_t LinkPairBit(std::uint32_t a, std::uint32_t b) {
  return std::uint32_t{1} << LinkPairIndex(a, b);
}

struct LinkPair {
  std::uint8_t a;
  std::uint8_t b;
};

// The pair with triangular index `index` (< kMaxLinkPairs); {0xFF, 0xFF} beyond.
constexpr LinkPair LinkPairAt(std::uint32_t index) {
  std::uint32_t at = 0;
  for (std::uint32_t a = 0; a < kMaxLinks; ++a) {
    for (std::uint32_t b = a + 1; b < kMaxLinks; ++b, ++at) {
      if (at == index) return {static_cast<std::uint8_t>(a), static_cast<std::uint8_t>(b)};
    }
  }
  return {0xFF, 0xFF};
}

// The pairs a model of `link_count` links has: bits of pairs with b < link_count.
constexpr std::uint32_t SelfPairsAllowed(std::uint32_t link_count) {
  std::uint32_t mask = 0;
  for (std::uint32_t b = 1; b < link_count && b < kMaxLinks; ++b) {
    for (std::uint32_t a = 0; a < b; ++a) mask |= LinkPairBit(a, b);
  }
  return mask;
}

// floor(|a - b|) - max(ra, 0) - max(rb, 0), saturated to int32: never above
// the true distance between the two balls (a negative radius is a point).
// Ranges: the differences are int64 of int32 (|d| < 2^32); when every |d| <
// 2^31 the squares sum below 3 * 2^62 < 2^64 and Isqrt64 is the exact floor;
// otherwise max |d| (<= the distance) stands for it. The subtraction is in
// int64: |distance| < 2^33, each radius < 2^31.
std::int32_t SphereSphereClearanceUm(const Vec3Um& a, std::int32_t ra, const Vec3Um& b, std::int32_t rb);

// Whether |a - b| >= max(ra, 0) + max(rb, 0) + margin is proven, without a
// square root: true when the sum is <= 0 or one axis alone covers it, else by
// the squares, which are exact when the sum is below 2^31 (every |d| below it
// too); false (not proven) otherwise.
bool SpheresApart(const Vec3Um& a, std::int32_t ra, const Vec3Um& b, std::int32_t rb, std::int64_t margin_um);

// A lower bound of |a - b| without a square root: |d| >= max |d_i| and
// |d| >= (|d_x| + |d_y| + |d_z|) / √3, with 1/√3 rounded down to
// 37837 / 2^16. |d_i| < 2^32, so the sum times 37837 stays below 2^50.
std::int64_t CoarseDistanceUm(const Vec3Um& a, const Vec3Um& b);

// ||R^T R||_inf <= 1 + 2^-20 (Q60): spectral norm <= 1 + 2^-21, what the
// bounds' pose slack assumes (as the culled environment pass checks it).
bool PoseWithinSlack(const PoseUm& pose);

// The minimum over the configured pairs and the pair that has it
// (kNoSelfPair and INT32_MAX with none).
struct SelfClearance {
  std::int32_t min_um;
  std::uint8_t pair;
};

// What a self pass keeps between its calls: bounds built once per model and
// the posed centres of one pass (pose caches, valid for one `epoch`).
struct SelfScratch {
  SphereUm link_bound[kMaxLinks];  // bound of the link's cluster bounds, link frame
  bool link_bound_ok[kMaxLinks];
  std::uint32_t sphere_offset[kMaxLinks];  // link l's spheres at posed_sphere[offset ..)
  Vec3Um posed_bound[kMaxClusters];
  Vec3Um posed_sphere[kMaxSpheres];
  std::uint32_t cluster_epoch[kMaxClusters];  // posed_sphere of the cluster's members is this pass's
  std::uint32_t bound_epoch[kMaxLinks];       // posed_bound of the link's clusters is this pass's
  std::uint32_t epoch;
  // Per link, the last pose seen, whether it is within the slack and its
  // posed link bound: a link whose pose did not change (the tracks always,
  // the house while the swing holds) is not checked again.
  PoseUm seen_pose[kMaxLinks];
  bool seen_valid[kMaxLinks];
  bool seen_within_slack[kMaxLinks];
  Vec3Um seen_link_centre[kMaxLinks];
};

// The link bounds, from the clusters built for `model` (call after
// BuildClusterBounds). Links without clusters are evaluated without culling.
void BuildSelfBounds(const ManipulatorModel& model, const ClusterBounds& clusters, SelfScratch& scratch);

// The self-clearance of the pairs in `pair_mask` (bits of pairs the model has
// not are skipped: the configuration is checked where it is loaded), posed by
// poses[0 .. model.LinkCount()). exact: every pair exact (no culling, T
// ignored); else exact below exact_below_um. work.sphere_pair_tests counts
// the sphere-sphere tests, bounds included.
SelfClearance EvaluateSelfClearance(const ManipulatorModel& model, const ClusterBounds& clusters, SelfScratch& scratch,
                                    std::uint32_t pair_mask, const PoseUm* poses, std::int32_t exact_below_um,
                                    bool exact, WorkCounter& work);

}  // namespace core
