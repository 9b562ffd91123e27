// The fast path of core/clearance (what the cycle costs on a Cortex-M),
// in both its forms (the 64-bit host's and the 32-bit core's, the latter
// through narrow_forms.hpp) against two references, bit for bit, on random maps, poses and
// spheres near and beyond the map's borders and the int32 extremes:
//   - SphereClearanceUm(map, Apply(pose, c), r) per sphere (the definition);
//   - the implementation it replaced (kept below, verbatim but for the
//     names), for the culled path, whose values above the threshold are
//     lower bounds that must not change either.
// Values, minima, marks, mark counts and voxel reads must all agree.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "core/clearance/clearance.hpp"
#include "core/clearance/cluster_bounds.hpp"
#include "core/clearance/evaluator.hpp"
#include "core/fixed/angle.hpp"
#include "core/fixed/fixed_math.hpp"
#include "host_tests/core/clearance/narrow_forms.hpp"

namespace {

using core::SphereUm;
using core::Vec3Um;
using core::WorkCounter;
namespace fx = core::fx;

// ---------------------------------------------------------------------------
// The previous implementation (commit fed59fe, core/clearance/clearance.cpp):
// 64-bit offsets, a 64x64 reciprocal multiply.
namespace previous {
using namespace core;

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

struct FastContext {
  FastLink f;
  Reciprocal inv;
  std::size_t nx, ny, nz;
  const std::uint8_t* codes;
  std::int64_t step;
  std::int64_t hd;
};

struct Offsets {
  std::int64_t x, y, z;
};

inline Offsets PoseOffsets(const FastLink& f, const Vec3Um& c_um) {
  const std::int64_t cx = c_um.x, cy = c_um.y, cz = c_um.z;
  return {RoundQ30(f.r[0][0] * cx + f.r[0][1] * cy + f.r[0][2] * cz) + f.offset[0],
          RoundQ30(f.r[1][0] * cx + f.r[1][1] * cy + f.r[1][2] * cz) + f.offset[1],
          RoundQ30(f.r[2][0] * cx + f.r[2][1] * cy + f.r[2][2] * cz) + f.offset[2]};
}

template <typename Sink>
inline std::uint32_t FastSpheres(const FastContext& x, const SphereUm* spheres, std::uint32_t begin, std::uint32_t end,
                                 std::int64_t& link_min_out, Sink& sink) {
  std::int64_t link_min = link_min_out;
  std::uint32_t outside = 0;                     // reads = spheres - outside: no counter on the common path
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

std::int32_t CulledEntry(const VoxelMapView& map, const LinkModel& link, const ClusterBounds& clusters, std::uint32_t l,
                         const PoseUm& pose, std::int32_t exact_below_um, WorkCounter& work, std::int32_t mark_below_um,
                         std::uint32_t* bits, std::uint32_t* count) {
  const bool ok = l < clusters.link_count && clusters.count[l] != 0 && clusters.spheres[l] == link.spheres &&
                  clusters.sphere_count[l] == link.sphere_count;
  std::uint32_t n = 0;
  auto mark = [&](std::uint32_t s, std::int64_t c) {
    if (bits != nullptr && fx::SaturateToInt32(c) < mark_below_um) {
      bits[s / 32] |= std::uint32_t{1} << (s % 32);
      ++n;
    }
  };
  std::int32_t m;
  if (!ok) {
    m = LinkClearance(map, link, pose, work, mark);
  } else {
    const std::int32_t t = bits != nullptr && mark_below_um > exact_below_um ? mark_below_um : exact_below_um;
    m = CulledLinkClearance(map, link, clusters.bound + clusters.first[l], clusters.count[l], pose, t, work, mark);
  }
  if (count != nullptr) *count += n;
  return m;
}
}  // namespace previous
// ---------------------------------------------------------------------------

std::int32_t Uniform(std::mt19937_64& rng, std::int64_t lo, std::int64_t hi) {
  return static_cast<std::int32_t>(std::uniform_int_distribution<std::int64_t>(lo, hi)(rng));
}
std::int32_t Clamp32(std::int64_t v) { return fx::SaturateToInt32(v); }

struct Map {
  std::vector<std::uint8_t> codes;
  core::VoxelMapView view;
};

// A random map: small grids of any voxel size, anywhere inside ±2000 m
// (often against its edges), random codes with many 0 and 255.
bool RandomMap(std::mt19937_64& rng, Map& out) {
  core::VoxelGridGeometry g{};
  g.nx = static_cast<std::uint16_t>(Uniform(rng, 1, 12));
  g.ny = static_cast<std::uint16_t>(Uniform(rng, 1, 12));
  g.nz = static_cast<std::uint16_t>(Uniform(rng, 1, 12));
  switch (Uniform(rng, 0, 3)) {
    case 0: g.voxel_um = core::kMinVoxelUm; break;
    case 1: g.voxel_um = core::kMaxVoxelUm; break;
    case 2: g.voxel_um = Uniform(rng, 1, 8) << Uniform(rng, 10, 20); break;  // powers of two times small
    default: g.voxel_um = Uniform(rng, core::kMinVoxelUm, core::kMaxVoxelUm); break;
  }
  g.code_step_um =
      Uniform(rng, 0, 3) == 0 ? core::kMaxCodeStepUm : Uniform(rng, core::kMinCodeStepUm, core::kMaxCodeStepUm);
  const std::int64_t span[3] = {std::int64_t{g.nx} * g.voxel_um, std::int64_t{g.ny} * g.voxel_um,
                                std::int64_t{g.nz} * g.voxel_um};
  std::int32_t* origin[3] = {&g.origin_um.x, &g.origin_um.y, &g.origin_um.z};
  for (int a = 0; a < 3; ++a) {
    const std::int64_t lo = -core::kMaxMapExtentUm, hi = core::kMaxMapExtentUm - span[a];
    if (hi < lo) return false;
    const int kind = Uniform(rng, 0, 3);
    *origin[a] = kind == 0   ? static_cast<std::int32_t>(lo)
                 : kind == 1 ? static_cast<std::int32_t>(hi)
                             : Uniform(rng, lo, hi);
  }
  out.codes.resize(std::size_t{g.nx} * g.ny * g.nz);
  for (auto& c : out.codes) {
    const int kind = Uniform(rng, 0, 5);
    c = static_cast<std::uint8_t>(kind == 0 ? 0 : kind == 1 ? 255 : Uniform(rng, 0, 255));
  }
  const auto r = core::VoxelMapView::Create(g, out.codes.data(), out.codes.size());
  if (!r.ok()) return false;
  out.view = r.value();
  return true;
}

// A random rotation-like matrix: proper rotations (what the kinematics
// compose), ones nudged by a few LSB, entries that are multiples of 2^28
// (rounding ties for odd coordinates), and arbitrary entries up to and
// beyond the fast path's bound 1.25 * 2^30 (up to what Rotate() allows).
core::Mat3Q30 RandomRotation(std::mt19937_64& rng) {
  core::Mat3Q30 r{};
  const int kind = Uniform(rng, 0, 4);
  if (kind <= 1) {
    const core::BinaryAngle yaw{static_cast<std::int32_t>(rng())}, pitch{static_cast<std::int32_t>(rng())};
    r = core::Multiply(core::RotationZ(core::SinCos(yaw)), core::RotationPitchUp(core::SinCos(pitch)));
    if (kind == 1) {
      for (auto& row : r.m)
        for (auto& e : row) e = Clamp32(std::int64_t{e} + Uniform(rng, -4, 4));
    }
    return r;
  }
  constexpr std::int64_t kBound = std::int64_t{core::kQ30One} + (core::kQ30One >> 2);
  // Rotate() itself needs 3 * |R_ij| * 2^31 < 2^63: no larger entries.
  constexpr std::int64_t kRotateMax = (std::int64_t{1} << 32) / 3 - 1;
  for (auto& row : r.m) {
    for (auto& e : row) {
      if (kind == 2) {
        e = Uniform(rng, -5, 5) * (std::int32_t{1} << 28);
      } else if (kind == 3) {
        e = Uniform(rng, -kBound, kBound);
      } else {
        const int pick = Uniform(rng, 0, 3);
        e = pick == 0   ? Clamp32(kBound)
            : pick == 1 ? Clamp32(-kBound)
            : pick == 2 ? Clamp32(kBound + 1)
                        : Uniform(rng, -kRotateMax, kRotateMax);
      }
    }
  }
  return r;
}

// An int32 from a mix: extremes, near zero (odd ones make ties), near a
// reference, anything.
std::int32_t RandomCoordinate(std::mt19937_64& rng, std::int64_t near) {
  switch (Uniform(rng, 0, 5)) {
    case 0: return Uniform(rng, 0, 1) ? fx::kInt32Max - Uniform(rng, 0, 3) : fx::kInt32Min + Uniform(rng, 0, 3);
    case 1: return Uniform(rng, -7, 7);
    case 2: return Clamp32(near + Uniform(rng, -3, 3));
    case 3: return Clamp32(near + Uniform(rng, -3'000'000, 3'000'000));
    default: return static_cast<std::int32_t>(rng());
  }
}

// A translation that puts the link frame's origin near the map (on a border,
// a voxel boundary, inside) or near the int32 extremes.
Vec3Um RandomTranslation(std::mt19937_64& rng, const core::VoxelMapView& map) {
  const auto& g = map.geometry();
  const std::int64_t o[3] = {g.origin_um.x, g.origin_um.y, g.origin_um.z};
  const std::int64_t n[3] = {g.nx, g.ny, g.nz};
  std::int32_t t[3];
  for (int a = 0; a < 3; ++a) {
    const std::int64_t boundary = o[a] + std::int64_t{Uniform(rng, 0, static_cast<std::int32_t>(n[a]))} * g.voxel_um;
    t[a] = Uniform(rng, 0, 1) ? Clamp32(boundary + Uniform(rng, -3, 3)) : RandomCoordinate(rng, boundary);
  }
  return {t[0], t[1], t[2]};
}

// Spheres around a link frame: centres whose posed image falls near voxel
// boundaries and map borders (through R^T for proper rotations), near the
// frame's origin, or anywhere; radii from the whole int32 range.
std::vector<SphereUm> RandomSpheres(std::mt19937_64& rng, const core::VoxelMapView& map, const core::PoseUm& pose,
                                    std::size_t count) {
  const auto& g = map.geometry();
  std::vector<SphereUm> s(count);
  for (auto& sphere : s) {
    const std::int64_t o[3] = {g.origin_um.x, g.origin_um.y, g.origin_um.z};
    const std::int64_t n[3] = {g.nx, g.ny, g.nz};
    const std::int64_t t[3] = {pose.translation_um.x, pose.translation_um.y, pose.translation_um.z};
    // A world target on a voxel boundary, a little off it, back to the link
    // frame through the transpose (exact enough for a rotation).
    double w[3];
    for (int a = 0; a < 3; ++a) {
      w[a] =
          static_cast<double>(o[a] + std::int64_t{Uniform(rng, -1, static_cast<std::int32_t>(n[a]) + 1)} * g.voxel_um +
                              Uniform(rng, -2, 2) - t[a]);
    }
    std::int64_t local[3];
    for (int b = 0; b < 3; ++b) {
      double v = 0;
      for (int a = 0; a < 3; ++a) v += pose.rotation.m[a][b] / 1073741824.0 * w[a];
      local[b] = static_cast<std::int64_t>(v);
    }
    std::int32_t c[3];
    const int kind = Uniform(rng, 0, 3);
    for (int b = 0; b < 3; ++b) {
      c[b] = kind <= 1   ? Clamp32(local[b])
             : kind == 2 ? Clamp32(local[b] + Uniform(rng, -3, 3))
                         : RandomCoordinate(rng, local[b]);
    }
    sphere.centre_um = {c[0], c[1], c[2]};
    switch (Uniform(rng, 0, 4)) {
      case 0: sphere.radius_um = Uniform(rng, 0, 1) ? fx::kInt32Max : fx::kInt32Min; break;
      case 1: sphere.radius_um = static_cast<std::int32_t>(rng()); break;
      case 2: sphere.radius_um = Uniform(rng, -1000, 1000); break;
      default: sphere.radius_um = Uniform(rng, 0, core::kMaxSphereRadiusUm); break;
    }
  }
  return s;
}

struct Marks {
  std::vector<std::uint32_t> bits;
  std::uint32_t count = 0;
  explicit Marks(std::size_t n) : bits((n + 31) / 32 + 1, 0) {}
};

TEST(ClearanceFastPath, EverySphereAsApplyThenSphereClearance) {
  std::mt19937_64 rng(0xFA57u);
  std::uint32_t fast_links = 0, ties_seen = 0, inside = 0, outside = 0;
  for (int trial = 0; trial < 8000; ++trial) {
    Map map;
    if (!RandomMap(rng, map)) continue;
    core::PoseUm pose{RandomRotation(rng), RandomTranslation(rng, map.view)};
    const std::vector<SphereUm> spheres =
        RandomSpheres(rng, map.view, pose, static_cast<std::size_t>(Uniform(rng, 1, 40)));
    const core::LinkModel link{spheres.data(), static_cast<std::uint32_t>(spheres.size()), core::LinkMode::kSticky};
    const std::int32_t mark =
        Uniform(rng, 0, 3) == 0 ? static_cast<std::int32_t>(rng()) : Uniform(rng, -2'000'000, 300'000'000);

    WorkCounter exact_work;
    std::vector<std::int32_t> expected;
    std::int32_t expected_min = fx::kInt32Max;
    Marks expected_marks(spheres.size());
    for (std::size_t s = 0; s < spheres.size(); ++s) {
      const Vec3Um p = core::Apply(pose, spheres[s].centre_um);
      const std::int32_t c = core::SphereClearanceUm(map.view, p, spheres[s].radius_um, exact_work);
      expected.push_back(c);
      expected_min = fx::Min(expected_min, c);
      if (c < mark) {
        expected_marks.bits[s / 32] |= std::uint32_t{1} << (s % 32);
        ++expected_marks.count;
      }
      (c == core::kOutsideMapClearanceUm ? outside : inside)++;
      for (int a = 0; a < 3; ++a) {
        const std::int64_t sum = std::int64_t{pose.rotation.m[a][0]} * spheres[s].centre_um.x +
                                 std::int64_t{pose.rotation.m[a][1]} * spheres[s].centre_um.y +
                                 std::int64_t{pose.rotation.m[a][2]} * spheres[s].centre_um.z;
        if ((sum & ((std::int64_t{1} << 30) - 1)) == (std::int64_t{1} << 29)) ++ties_seen;
      }
    }
    bool fast = true;
    for (const auto& row : pose.rotation.m)
      for (const std::int32_t e : row) fast = fast && fx::Abs64(e) <= core::kQ30One + (core::kQ30One >> 2);
    fast_links += fast ? 1 : 0;

    // Per sphere.
    core::ManipulatorModel model{};
    model.links[0] = link;
    model.link_count = 1;
    std::vector<std::int32_t> got(spheres.size(), 12345);
    WorkCounter w1;
    core::EvaluateSphereClearances(map.view, model, &pose, got.data(), static_cast<std::uint32_t>(got.size()), w1);
    ASSERT_EQ(got, expected) << "trial " << trial;
    ASSERT_EQ(w1.voxel_reads, exact_work.voxel_reads) << "trial " << trial;

    // Minimum and marks.
    WorkCounter w2;
    Marks marks(spheres.size());
    core::SphereMarks sphere_marks{mark, marks.bits.data(), 0};
    EXPECT_EQ(core::EvaluateLinkClearance(map.view, link, pose, w2, sphere_marks), expected_min) << "trial " << trial;
    marks.count = sphere_marks.count;
    EXPECT_EQ(marks.bits, expected_marks.bits) << "trial " << trial;
    EXPECT_EQ(marks.count, expected_marks.count) << "trial " << trial;
    EXPECT_EQ(w2.voxel_reads, exact_work.voxel_reads) << "trial " << trial;
    WorkCounter w3;
    EXPECT_EQ(core::EvaluateLinkClearance(map.view, link, pose, w3), expected_min) << "trial " << trial;

    // The 32-bit core's form of the same path, run here under the sanitizers.
    WorkCounter w5, w6;
    Marks narrow_marks(spheres.size());
    core::SphereMarks narrow_sphere_marks{mark, narrow_marks.bits.data(), 0};
    EXPECT_EQ(narrow::EvaluateLinkClearance(map.view, link, pose, w5, narrow_sphere_marks), expected_min)
        << "trial " << trial;
    narrow_marks.count = narrow_sphere_marks.count;
    EXPECT_EQ(narrow_marks.bits, expected_marks.bits) << "trial " << trial;
    EXPECT_EQ(narrow_marks.count, expected_marks.count) << "trial " << trial;
    EXPECT_EQ(w5.voxel_reads, exact_work.voxel_reads) << "trial " << trial;
    EXPECT_EQ(narrow::EvaluateLinkClearance(map.view, link, pose, w6), expected_min) << "trial " << trial;
    if (testing::Test::HasFailure()) return;

    // The previous implementation agreed too (the references agree).
    WorkCounter w4;
    Marks old_marks(spheres.size());
    EXPECT_EQ(previous::CulledEntry(map.view, link, core::ClusterBounds{}, 0, pose, 0, w4, mark, old_marks.bits.data(),
                                    &old_marks.count),
              expected_min);
    EXPECT_EQ(old_marks.bits, expected_marks.bits);
  }
  // The mix reached what it is for.
  std::printf("fast path: %u links by the fast path, %u rounding ties, %u spheres inside, %u outside\n", fast_links,
              ties_seen, inside, outside);
  EXPECT_GT(fast_links, 3000u);
  EXPECT_GT(ties_seen, 300u);
  EXPECT_GT(inside, 10000u);
  EXPECT_GT(outside, 10000u);
}

// A link of compact clusters posed inside the map (through R^T, so near a
// random point of it for proper rotations), a few spheres anywhere: for the
// culled path.
std::vector<SphereUm> CompactLink(std::mt19937_64& rng, const core::VoxelMapView& map, const core::PoseUm& pose,
                                  std::size_t count) {
  const auto& g = map.geometry();
  const std::int64_t o[3] = {g.origin_um.x, g.origin_um.y, g.origin_um.z};
  const std::int64_t n[3] = {g.nx, g.ny, g.nz};
  const std::int64_t t[3] = {pose.translation_um.x, pose.translation_um.y, pose.translation_um.z};
  double w[3];
  for (int a = 0; a < 3; ++a) w[a] = static_cast<double>(o[a] + Uniform(rng, 0, n[a] * g.voxel_um - 1) - t[a]);
  std::int64_t anchor[3];
  for (int b = 0; b < 3; ++b) {
    double v = 0;
    for (int a = 0; a < 3; ++a) v += pose.rotation.m[a][b] / 1073741824.0 * w[a];
    anchor[b] = static_cast<std::int64_t>(v);
  }
  std::vector<SphereUm> s = RandomSpheres(rng, map, pose, count);
  const std::int32_t spread = Uniform(rng, 1, g.voxel_um);
  for (auto& sphere : s) {
    if (Uniform(rng, 0, 200) == 0) continue;  // a few stay anywhere (the link is then left exact)
    sphere.centre_um = {Clamp32(anchor[0] + Uniform(rng, -spread, spread)),
                        Clamp32(anchor[1] + Uniform(rng, -spread, spread)),
                        Clamp32(anchor[2] + Uniform(rng, -spread, spread))};
    if (Uniform(rng, 0, 50) != 0) sphere.radius_um = Uniform(rng, -1000, std::min(400'000, g.voxel_um));
  }
  return s;
}

// Returns true if culling saved reads (a cluster stood for its members).
bool CompareCulled(const core::VoxelMapView& map, const core::ManipulatorModel& model,
                   const core::ClusterBounds& clusters, std::uint32_t l, const core::PoseUm& pose, std::int32_t t,
                   std::int32_t mark, bool with_marks, int trial) {
  const core::LinkModel& link = model.links[l];
  WorkCounter w_new, w_old;
  Marks m_new(link.sphere_count), m_old(link.sphere_count);
  std::uint32_t* bits_old = with_marks ? m_old.bits.data() : nullptr;
  core::SphereMarks marks_new{mark, m_new.bits.data(), 0};
  const std::int32_t v_new = with_marks
                                 ? core::EvaluateLinkClearanceCulled(map, link, clusters, l, pose, t, w_new, marks_new)
                                 : core::EvaluateLinkClearanceCulled(map, link, clusters, l, pose, t, w_new);
  m_new.count = marks_new.count;
  const std::int32_t v_old =
      previous::CulledEntry(map, link, clusters, l, pose, t, w_old, mark, bits_old, &m_old.count);
  EXPECT_EQ(v_new, v_old) << "trial " << trial;
  EXPECT_EQ(w_new.voxel_reads, w_old.voxel_reads) << "trial " << trial;
  EXPECT_EQ(m_new.bits, m_old.bits) << "trial " << trial;
  EXPECT_EQ(m_new.count, m_old.count) << "trial " << trial;
  // The 32-bit core's form.
  WorkCounter w_narrow;
  Marks m_narrow(link.sphere_count);
  core::SphereMarks marks_narrow{mark, m_narrow.bits.data(), 0};
  EXPECT_EQ(with_marks ? narrow::EvaluateLinkClearanceCulled(map, link, clusters, l, pose, t, w_narrow, marks_narrow)
                       : narrow::EvaluateLinkClearanceCulled(map, link, clusters, l, pose, t, w_narrow),
            v_old)
      << "trial " << trial;
  m_narrow.count = marks_narrow.count;
  EXPECT_EQ(w_narrow.voxel_reads, w_old.voxel_reads) << "trial " << trial;
  EXPECT_EQ(m_narrow.bits, m_old.bits) << "trial " << trial;
  EXPECT_EQ(m_narrow.count, m_old.count) << "trial " << trial;
  WorkCounter exact;
  core::EvaluateLinkClearance(map, link, pose, exact);
  return w_new.voxel_reads < exact.voxel_reads;
}

TEST(ClearanceFastPath, CulledPathAsBefore) {
  std::mt19937_64 rng(0xC0DEu);
  std::uint32_t culled_runs = 0, saved = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    Map map;
    if (!RandomMap(rng, map)) continue;
    core::PoseUm pose{RandomRotation(rng), RandomTranslation(rng, map.view)};
    std::vector<std::vector<SphereUm>> links;
    for (int l = 0; l < 2; ++l)
      links.push_back(CompactLink(rng, map.view, pose, static_cast<std::size_t>(Uniform(rng, 1, 50))));
    core::ManipulatorModel model{};
    for (std::size_t l = 0; l < links.size(); ++l) {
      model.links[l] = {links[l].data(), static_cast<std::uint32_t>(links[l].size()), core::LinkMode::kSticky};
    }
    model.link_count = static_cast<std::uint32_t>(links.size());
    core::ClusterBounds clusters{};
    culled_runs += core::BuildClusterBounds(model, clusters) > 0 ? 1 : 0;
    for (int k = 0; k < 4; ++k) {
      const std::int32_t top = 255 * map.view.geometry().code_step_um;  // the largest code's distance
      const std::int32_t t = k == 0 ? fx::kInt32Max : k == 1 ? fx::kInt32Min : Uniform(rng, -1'000'000, top);
      const std::int32_t mark =
          Uniform(rng, 0, 2) == 0 ? static_cast<std::int32_t>(rng()) : Uniform(rng, -1'000'000, 100'000'000);
      for (std::uint32_t l = 0; l < model.link_count; ++l) {
        saved += CompareCulled(map.view, model, clusters, l, pose, t, mark, k % 2 == 0, trial) ? 1 : 0;
        if (testing::Test::HasFailure()) return;
      }
    }
    // Whole-manipulator form.
    core::ClearanceReport a{}, b{};
    WorkCounter wa, wb;
    const core::PoseUm poses[2] = {pose, pose};
    core::ClearanceEvaluator(map.view, model, core::ClearancePath::kCulled).Manipulator(poses, 50'000, a, wa);
    for (std::uint32_t l = 0; l < model.link_count; ++l) {
      b.link_um[l] =
          previous::CulledEntry(map.view, model.links[l], clusters, l, pose, 50'000, wb, 0, nullptr, nullptr);
    }
    for (std::uint32_t l = 0; l < model.link_count; ++l) EXPECT_EQ(a.link_um[l], b.link_um[l]) << "trial " << trial;
    EXPECT_EQ(wa.voxel_reads, wb.voxel_reads) << "trial " << trial;
  }
  std::printf("culled path: %u models with clusters, %u evaluations where culling saved reads\n", culled_runs, saved);
  EXPECT_GT(culled_runs, 1000u);
  EXPECT_GT(saved, 300u);
}

// Maps too wide for the 32-bit reciprocal (m >= 2^32) take the plain path;
// m == 2^32 exactly (a power-of-two voxel over 2147 m) still culls, as
// before. Both as the references.
TEST(ClearanceFastPath, WideMapsAsBefore) {
  std::mt19937_64 rng(0x1DEu);
  struct Wide {
    std::uint16_t nx;
    std::int32_t rho;
  };
  const Wide wides[] = {{3000, 1 << 20}, {3800, 1'000'000}, {2100, 1'000'000}, {2000, 1 << 20}, {399, 10'000'000}};
  for (const Wide& wide : wides) {
    std::uint32_t saved = 0;
    Map map;
    const core::VoxelGridGeometry g{wide.nx, 6, 6, {-1'999'000'000, -5'000'000, 0}, wide.rho, 50'000};
    map.codes.resize(std::size_t{g.nx} * g.ny * g.nz);
    for (auto& c : map.codes) c = static_cast<std::uint8_t>(Uniform(rng, 0, 255));
    const auto r = core::VoxelMapView::Create(g, map.codes.data(), map.codes.size());
    ASSERT_TRUE(r.ok()) << wide.nx;
    map.view = r.value();
    for (int trial = 0; trial < 300; ++trial) {
      core::PoseUm pose{RandomRotation(rng), RandomTranslation(rng, map.view)};
      std::vector<SphereUm> spheres = CompactLink(rng, map.view, pose, static_cast<std::size_t>(Uniform(rng, 1, 40)));
      core::ManipulatorModel model{};
      model.links[0] = {spheres.data(), static_cast<std::uint32_t>(spheres.size()), core::LinkMode::kSticky};
      model.link_count = 1;
      core::ClusterBounds clusters{};
      core::BuildClusterBounds(model, clusters);
      const std::int32_t t = Uniform(rng, -1'000'000, 12'000'000);
      saved += CompareCulled(map.view, model, clusters, 0, pose, t, Uniform(rng, -1'000'000, 12'000'000), true, trial);
      if (testing::Test::HasFailure()) return;
      std::vector<std::int32_t> got(spheres.size());
      WorkCounter w;
      core::EvaluateSphereClearances(map.view, model, &pose, got.data(), static_cast<std::uint32_t>(got.size()), w);
      for (std::size_t s = 0; s < spheres.size(); ++s) {
        WorkCounter e;
        ASSERT_EQ(got[s],
                  core::SphereClearanceUm(map.view, core::Apply(pose, spheres[s].centre_um), spheres[s].radius_um, e))
            << wide.nx << " trial " << trial;
      }
    }
    // Culling happens on these maps as it did (m <= 2^32), not on wider ones.
    std::printf("wide map %u x %d um: culling saved reads %u times\n", wide.nx, wide.rho, saved);
    if (wide.nx == 3000 || wide.nx == 2000) {
      EXPECT_GT(saved, 0u) << wide.nx;
    }
  }
}

// Posed offsets d_a = q_a + t_a - o_a of 2^32 and more (or -2^32 and less)
// plus a point inside the map: their low 32 bits would index the map, and
// the fast path must see them as outside, as Apply() does (it saturates).
TEST(ClearanceFastPath, OffsetsBeyond32BitsDoNotAlias) {
  std::vector<std::uint8_t> codes(8 * 8 * 8, 200);
  const core::VoxelGridGeometry g{8, 8, 8, {-100'000'000, -100'000'000, -100'000'000}, 10'000'000, 100'000};
  const auto r = core::VoxelMapView::Create(g, codes.data(), codes.size());
  ASSERT_TRUE(r.ok());
  const core::VoxelMapView map = r.value();
  constexpr std::int32_t kBig = core::kQ30One + (core::kQ30One >> 2);  // 1.25 * 2^30: still the fast path
  std::uint32_t checked = 0;
  for (const int side : {1, -1}) {
    // t - o = ±2e9 (allowed by condition (2)), so that q = ±2^32 + target -
    // (t - o) fits 1.25 * int32.
    const std::int32_t t = side > 0 ? 1'900'000'000 : -2'000'000'000 + 100'000'000 + 80'000'000;
    for (int axis = 0; axis < 3; ++axis) {
      for (const std::int64_t target :
           {std::int64_t{0}, std::int64_t{5}, std::int64_t{35'000'000}, std::int64_t{79'999'999}}) {
        const std::int64_t off = std::int64_t{t} - g.origin_um.x;
        const std::int64_t q = side * (std::int64_t{1} << 32) + target - off;
        const std::int64_t c_axis = q * 4 / 5;  // q = 1.25 * c
        for (std::int64_t dc = -3; dc <= 3; ++dc) {
          core::PoseUm pose{};
          pose.rotation.m[axis][axis] = kBig;
          pose.rotation.m[(axis + 1) % 3][(axis + 1) % 3] = core::kQ30One;
          pose.rotation.m[(axis + 2) % 3][(axis + 2) % 3] = core::kQ30One;
          std::int32_t tr[3] = {0, 0, 0};
          tr[axis] = t;
          pose.translation_um = {tr[0], tr[1], tr[2]};
          std::int32_t c[3] = {-60'000'000, -60'000'000, -60'000'000};  // inside on the other axes
          c[axis] = Clamp32(c_axis + dc);
          const SphereUm sphere{{c[0], c[1], c[2]}, 1000};
          const core::LinkModel link{&sphere, 1, core::LinkMode::kSticky};
          WorkCounter w, e;
          const std::int32_t expected = core::SphereClearanceUm(map, core::Apply(pose, sphere.centre_um), 1000, e);
          ASSERT_EQ(expected, core::kOutsideMapClearanceUm) << axis << " " << target << " " << dc;
          EXPECT_EQ(core::EvaluateLinkClearance(map, link, pose, w), expected) << axis << " " << target << " " << dc;
          EXPECT_EQ(narrow::EvaluateLinkClearance(map, link, pose, w), expected) << axis << " " << target << " " << dc;
          EXPECT_EQ(w.voxel_reads, 0u);
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 2u * 3 * 4 * 7);
}

// Rounding ties (R_aa c_a = 2^29 mod 2^30) whose posed point falls on a
// voxel boundary or a map border: round half away from zero decides the
// voxel, so both forms must break ties exactly as Rotate() does.
TEST(ClearanceFastPath, TiesOnVoxelBoundaries) {
  std::vector<std::uint8_t> codes(4 * 4 * 4);
  for (std::size_t n = 0; n < codes.size(); ++n) codes[n] = static_cast<std::uint8_t>(n + 1);
  const core::VoxelGridGeometry g{4, 4, 4, {-2000, 1000, 7000}, 1000, 100};
  const auto r = core::VoxelMapView::Create(g, codes.data(), codes.size());
  ASSERT_TRUE(r.ok());
  const core::VoxelMapView map = r.value();
  const std::int32_t origin[3] = {g.origin_um.x, g.origin_um.y, g.origin_um.z};
  std::uint32_t ties = 0, inside = 0;
  for (int axis = 0; axis < 3; ++axis) {
    for (const std::int32_t entry : {1 << 29, -(1 << 29), 3 << 28, -(3 << 28), 5 << 28}) {
      for (std::int32_t c = -41; c <= 41; c += 2) {
        const std::int64_t s = std::int64_t{entry} * c;
        const std::int64_t q = fx::RoundShiftRight(s, 30);
        ties += (s & ((1 << 30) - 1)) == (1 << 29) ? 1 : 0;
        for (const std::int32_t boundary : {0, 1000, 2000, 4000}) {
          for (const std::int32_t delta : {-1, 0}) {
            core::PoseUm pose{core::kIdentityQ30, {}};
            pose.rotation.m[axis][axis] = entry;
            std::int32_t t[3] = {-1500, 1500, 7500};  // voxel 0's centre on the other axes
            t[axis] = static_cast<std::int32_t>(origin[axis] + boundary + delta - q);
            pose.translation_um = {t[0], t[1], t[2]};
            std::int32_t centre[3] = {0, 0, 0};
            centre[axis] = c;
            const SphereUm sphere{{centre[0], centre[1], centre[2]}, 10};
            const core::LinkModel link{&sphere, 1, core::LinkMode::kSticky};
            WorkCounter e, w1, w2;
            const std::int32_t expected = core::SphereClearanceUm(map, core::Apply(pose, sphere.centre_um), 10, e);
            inside += e.voxel_reads;
            EXPECT_EQ(core::EvaluateLinkClearance(map, link, pose, w1), expected) << axis << " " << entry << " " << c;
            EXPECT_EQ(narrow::EvaluateLinkClearance(map, link, pose, w2), expected) << axis << " " << entry << " " << c;
            EXPECT_EQ(w1.voxel_reads, e.voxel_reads);
            EXPECT_EQ(w2.voxel_reads, e.voxel_reads);
          }
        }
      }
    }
  }
  EXPECT_GT(ties, 100u);
  EXPECT_GT(inside, 1000u);
}

// A default view (no map) reads every sphere as outside, on every path.
TEST(ClearanceFastPath, DefaultViewIsAllOutside) {
  const core::VoxelMapView none;
  const SphereUm spheres[] = {{{0, 0, 0}, 0}, {{1, -1, 5}, 100}};
  const core::LinkModel link{spheres, 2, core::LinkMode::kSticky};
  core::PoseUm pose{core::kIdentityQ30, {0, 0, 0}};
  WorkCounter w;
  EXPECT_EQ(core::EvaluateLinkClearance(none, link, pose, w), core::kOutsideMapClearanceUm);
  core::ManipulatorModel model{};
  model.links[0] = link;
  model.link_count = 1;
  core::ClusterBounds clusters{};
  ASSERT_EQ(core::BuildClusterBounds(model, clusters), 1u);
  EXPECT_EQ(core::EvaluateLinkClearanceCulled(none, link, clusters, 0, pose, 0, w), core::kOutsideMapClearanceUm);
  EXPECT_EQ(w.voxel_reads, 0u);
}

}  // namespace
