// The single-sphere slippery rule (method §3.2, Figure 4): which translation
// components of a command would carry the sphere towards an obstacle.
#pragma once

#include <cstdint>

#include "core/clearance/clearance.hpp"
#include "core/fixed/length.hpp"
#include "core/map/voxel_map.hpp"

namespace core {

// λ_x, λ_y, λ_z ∈ {0, 1} as bits. All set: the command passes whole.
struct LambdaMask {
  bool x = true;
  bool y = true;
  bool z = true;

  friend constexpr bool operator==(const LambdaMask&, const LambdaMask&) = default;
};

inline constexpr LambdaMask And(const LambdaMask& a, const LambdaMask& b) {
  return {a.x && b.x, a.y && b.y, a.z && b.z};
}

inline constexpr Vec3Um ApplyMask(const LambdaMask& m, const Vec3Um& d) {
  return {m.x ? d.x : 0, m.y ? d.y : 0, m.z ? d.z : 0};
}

// Voxel reads of one call: V(v_a), 3 faces, 3 edges, 1 corner.
inline constexpr std::uint32_t kMaxReadsPerSlipperyMask = 8;

// λ for one sphere whose centre is in voxel v_a, under command d (µm).
// A neighbour with a smaller code than V(v_a) lies towards an obstacle. Faces
// are tested first, then the edges and the corner among surviving
// components; a combined motion that collides keeps only its largest
// component (ties go to x, then y: the first of equals, as in the paper).
LambdaMask SlipperyMask(const VoxelMapView& map, const VoxelIndex& v_a, const Vec3Um& d, WorkCounter& work);

// What SlipperyMask needs of the command: its signs and magnitudes, the same
// for every sphere of a contact list, so they are worked out once.
struct SlipperyCommand {
  int sx, sy, sz;            // -1, 0 or 1
  std::uint32_t ax, ay, az;  // |d.x|, |d.y|, |d.z|
};
SlipperyCommand PrepareSlippery(const Vec3Um& d);
// SlipperyMask(map, v_a, d, work) for d = the prepared command.
LambdaMask SlipperyMask(const VoxelMapView& map, const VoxelIndex& v_a, const SlipperyCommand& d, WorkCounter& work);

}  // namespace core
