// The tangent slide: our extension of slippery motion (method §3.2) to
// stencils that are not aligned with the voxel grid.
//
// Why: the paper's Λ keeps or drops whole axis components. On a sloped face
// (the wave stencil's flanks) both the horizontal and the vertical component
// of "in and down" point into the surface, Λ drops both, and the bucket
// stops although motion along the slope is safe. The tangent slide removes
// only the component of the command along the surface normal, estimated from
// the distance map itself, and keeps the rest. It runs only where Λ gives
// nothing or its re-check fails, so on axis-aligned stencils the paper's rule
// decides exactly as before; its result is re-checked like Λ's, so safety
// never rests on the normal estimate.
#pragma once

#include <cstdint>

#include "core/clearance/clearance.hpp"
#include "core/fixed/length.hpp"
#include "core/map/voxel_map.hpp"

namespace core {

// A direction with components in Q14 (2^14 = 1). A unit vector has length
// 2^14 to within rounding.
struct DirectionQ14 {
  std::int32_t x;
  std::int32_t y;
  std::int32_t z;
};

inline constexpr std::int32_t kQ14One = 1 << 14;

// Voxel reads of one CodeGradient call: the six face neighbours.
inline constexpr std::uint32_t kMaxReadsPerCodeGradient = 6;

// The central difference gradient of the codes at voxel v, in code steps
// over two voxels: (V(i+1) - V(i-1), V(j+1) - V(j-1), V(k+1) - V(k-1)).
// Codes grow away from obstacles, so it points out of them; it is zero where
// the codes are flat (saturated, or a ridge equidistant from two faces).
struct CodeGradientSteps {
  std::int32_t x;
  std::int32_t y;
  std::int32_t z;
};
CodeGradientSteps CodeGradient(const VoxelMapView& map, const VoxelIndex& v, WorkCounter& work);

// Sums the gradients at the spheres in contact; Direction() normalises once,
// so the contact spheres cost no square root each.
struct GradientSum {
  std::int64_t x = 0;
  std::int64_t y = 0;
  std::int64_t z = 0;

  // g at `copies` contact spheres (in one voxel).
  void Add(const CodeGradientSteps& g, std::int64_t copies = 1) {
    x += g.x * copies;
    y += g.y * copies;
    z += g.z * copies;
  }
  // The outward unit normal; false when the sum is zero (flat, or opposed
  // gradients that cancel: no surface to slide along).
  bool Direction(DirectionQ14& out) const;
};

// The lift, as a fraction of the slid step, added along the normal: with it
// the bucket rises by at most 1/4 of its slide per cycle (a 14° climb).
// Why: the map's clearance is constant per voxel, so a sphere sliding along a
// slope at exactly k enters voxels whose centres lie nearer the surface and
// reads up to ρ√3/2 less; without a lift the re-check would fail and stop the
// slide. The operator's next command into the surface brings the bucket back.
inline constexpr std::int32_t kLiftDivisor = 4;

// The command with its component into the surface removed and the lift added,
// for the outward unit normal n. A command that does not point into the
// surface (d·n >= 0) is returned unchanged. *kept_um2 receives the squared
// length of what was kept before the lift: the slide's progress along the
// command. Every component stays within ±(|d| + |d|/4 + 2) µm, so no overflow
// for any int32 command below 2^30.
Vec3Um TangentSlide(const Vec3Um& d_um, const DirectionQ14& n, std::uint64_t* kept_um2);

// |d| in µm, rounded down: the length of the two steps below, computed once.
std::int64_t LengthUm(const Vec3Um& d_um);

// A step of |d| straight out along n: where the slide itself fails.
Vec3Um Climb(std::int64_t length_um, const DirectionQ14& n);

// A step of |d| straight up: where the step out fails too, above a surface
// that faces up (n.z > 0). Why: an arm at a joint limit cannot follow n (a
// bucket at full reach cannot step out along a slope that leans away), and
// its clipped pose meets the surface, so without this the bucket would stay
// frozen on the slope. Rising from a surface below never comes nearer it.
Vec3Um Rise(std::int64_t length_um);

}  // namespace core
