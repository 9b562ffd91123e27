// A non-owning view over a precomputed voxel distance map (method §2).
//
// Meaning of a code c stored for voxel v: c * code_step_um is never more than
// the Euclidean distance from v's centre to the nearest obstacle surface
// (0 inside an obstacle). Codes saturate at 255: "at least 255 * step".
// Voxels are cubes of edge voxel_um (ρ); voxel (i, j, k) spans
// origin + [i, i+1) * ρ on x, and likewise on y and z. x varies fastest.
//
// Any point outside the map reads as code 0: no known clearance is treated as
// in collision.
//
// Fine bricks (optional, brick_grid.hpp): some coarse voxels near surfaces
// carry a brick of n^3 fine voxels of edge ρ / n with their own code step δ_f
// and the same contract. A point's clearance is then the better of the two
// lower bounds (PointUm), and the brick is looked up only when the coarse
// code is within the band (code <= band_max_code).
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/fixed/length.hpp"
#include "core/map/brick_grid.hpp"
#include "core/status.hpp"

namespace core {

inline constexpr std::uint8_t kCodeMax = 255;

struct VoxelGridGeometry {
  std::uint16_t nx;
  std::uint16_t ny;
  std::uint16_t nz;
  Vec3Um origin_um;           // min corner of voxel (0, 0, 0)
  std::int32_t voxel_um;      // ρ, edge length
  std::int32_t code_step_um;  // δ, quantisation step of the codes
};

// Documented bounds on the geometry a view accepts.
inline constexpr std::int32_t kMinVoxelUm = 1000;        // 1 mm
inline constexpr std::int32_t kMaxVoxelUm = 10000000;    // 10 m
inline constexpr std::int32_t kMinCodeStepUm = 100;      // 0.1 mm
inline constexpr std::int32_t kMaxCodeStepUm = 1000000;  // 1 m
// The map must stay inside ±2000 m so that every index computation fits.
inline constexpr std::int64_t kMaxMapExtentUm = 2000LL * kUmPerM;

// ceil(√3 · ceil(edge / 2)): the farthest a µm point of a voxel of that edge
// can be from its centre (at floor(edge / 2) on each axis).
std::int32_t HalfDiagonalUm(std::int32_t edge_um);

struct VoxelIndex {
  std::uint32_t i;
  std::uint32_t j;
  std::uint32_t k;
};

class VoxelMapView {
 public:
  constexpr VoxelMapView() = default;

  // Checks every field and that code_count == nx * ny * nz.
  // Returns kInvalidArgument (zero dimension, resolution or step outside
  // bounds, null codes) or kOutOfRange (sizes disagree, map too large).
  static Result<VoxelMapView> Create(const VoxelGridGeometry& geometry, const std::uint8_t* codes,
                                     std::size_t code_count);

  const VoxelGridGeometry& geometry() const { return geometry_; }
  std::size_t voxel_count() const { return std::size_t{geometry_.nx} * geometry_.ny * geometry_.nz; }
  const std::uint8_t* codes() const { return codes_; }

  // ceil(ρ√3/2): the farthest a point can be from its voxel's centre.
  std::int32_t half_diagonal_um() const { return half_diagonal_um_; }

  // The voxel containing p, or false if p lies outside the map.
  bool Locate(const Vec3Um& p, VoxelIndex& out) const {
    // A default-constructed view (no map, ρ = 0) has no voxels: all outside,
    // and no division by zero.
    if (codes_ == nullptr) return false;
    const std::int64_t dx = std::int64_t{p.x} - geometry_.origin_um.x;
    const std::int64_t dy = std::int64_t{p.y} - geometry_.origin_um.y;
    const std::int64_t dz = std::int64_t{p.z} - geometry_.origin_um.z;
    if (dx < 0 || dy < 0 || dz < 0) return false;
    // int32 minus int32 is below 2^32, so the offsets fit uint32 and the
    // divisions are single hardware instructions on a Cortex-M3.
    const std::uint32_t rho = static_cast<std::uint32_t>(geometry_.voxel_um);
    const std::uint32_t i = static_cast<std::uint32_t>(dx) / rho;
    const std::uint32_t j = static_cast<std::uint32_t>(dy) / rho;
    const std::uint32_t k = static_cast<std::uint32_t>(dz) / rho;
    if (i >= geometry_.nx || j >= geometry_.ny || k >= geometry_.nz) return false;
    out = {i, j, k};
    return true;
  }

  // Code of voxel (i, j, k) offset by (di, dj, dk) in {-1, 0, 1}; 0 when the
  // neighbour lies outside the map.
  std::uint8_t CodeAt(const VoxelIndex& v, int di, int dj, int dk) const {
    const std::uint32_t i = v.i + static_cast<std::uint32_t>(di);  // wraps to huge when -1 at 0
    const std::uint32_t j = v.j + static_cast<std::uint32_t>(dj);
    const std::uint32_t k = v.k + static_cast<std::uint32_t>(dk);
    if (i >= geometry_.nx || j >= geometry_.ny || k >= geometry_.nz) return 0;
    return codes_[(std::size_t{k} * geometry_.ny + j) * geometry_.nx + i];
  }

  std::uint8_t CodeAt(const VoxelIndex& v) const { return CodeAt(v, 0, 0, 0); }

  // v's code in codes() when v is not on the map's border (its 26 neighbours
  // lie inside too), for rules that read them at fixed offsets; nullptr
  // otherwise, and without codes.
  const std::uint8_t* InteriorCentre(const VoxelIndex& v) const {
    const VoxelGridGeometry& g = geometry_;
    if (codes_ != nullptr && v.i >= 1 && v.j >= 1 && v.k >= 1 && v.i + 1 < g.nx && v.j + 1 < g.ny && v.k + 1 < g.nz) {
      return codes_ + (v.k * (std::size_t{g.nx} * g.ny) + std::size_t{v.j} * g.nx + v.i);
    }
    return nullptr;
  }

  // The 3 x 3 x 3 neighbourhood of a voxel, for rules that read several
  // neighbours (Λ, the code gradient): exactly CodeAt(v, di, dj, dk), with
  // the bounds checked once when v is not on the map's border.
  class Neighbourhood {
   public:
    Neighbourhood(const VoxelMapView& map, const VoxelIndex& v)
        : map_(map), v_(v), stride_y_(map.geometry_.nx), stride_z_(std::size_t{map.geometry_.nx} * map.geometry_.ny) {
      centre_ = map.InteriorCentre(v);
      interior_ = centre_ != nullptr;
    }
    std::uint8_t At(int di, int dj, int dk) const {
      if (!interior_) return map_.CodeAt(v_, di, dj, dk);
      const std::ptrdiff_t offset =
          di + dj * static_cast<std::ptrdiff_t>(stride_y_) + dk * static_cast<std::ptrdiff_t>(stride_z_);
      return centre_[offset];
    }

   private:
    const VoxelMapView& map_;
    VoxelIndex v_;
    std::size_t stride_y_;
    std::size_t stride_z_;
    const std::uint8_t* centre_ = nullptr;
    bool interior_ = false;
  };

  // V(p) of method §2: the code of the voxel containing p, 0 outside.
  std::uint8_t CodeAtPoint(const Vec3Um& p) const {
    VoxelIndex v{};
    if (!Locate(p, v)) return 0;
    return CodeAt(v);
  }

  // Centre of a voxel, in µm.
  Vec3Um CentreOf(const VoxelIndex& v) const;

  // The same view with fine bricks. Checks the brick geometry against this
  // map (ρ divisible by n, ρ / n and δ_f within the map's bounds, the
  // directory's box within the superblock grid) and every index of the two-level table against
  // the counts (kInvalidArgument, kOutOfRange); codes need no check (any
  // byte is a code).
  Result<VoxelMapView> WithBricks(const BrickGrid& bricks) const;

  bool has_bricks() const { return bricks_.brick_count != 0; }
  // The same map without its bricks: every value is the coarse bound.
  VoxelMapView CoarseOnly() const {
    VoxelMapView coarse = *this;
    coarse.bricks_ = BrickGrid{};
    coarse.brick_bytes_ = 0;
    coarse.fine_half_diagonal_um_ = 0;
    coarse.band_limit_ = -1;
    return coarse;
  }
  const BrickGrid& bricks() const { return bricks_; }
  std::int32_t fine_half_diagonal_um() const { return fine_half_diagonal_um_; }

  // The brick of coarse voxel (i, j, k), or kNoBrick. The indices must be
  // inside the map; every table entry was checked by WithBricks. A
  // superblock before the box wraps to a large offset and reads as outside.
  std::uint16_t BrickOf(std::uint32_t i, std::uint32_t j, std::uint32_t k) const {
    const std::uint32_t e = kBrickSuperblockEdge;
    const std::uint32_t bx = i / e - bricks_.box_first[0];
    const std::uint32_t by = j / e - bricks_.box_first[1];
    const std::uint32_t bz = k / e - bricks_.box_first[2];
    if (bx >= bricks_.box_count[0] || by >= bricks_.box_count[1] || bz >= bricks_.box_count[2]) return kNoBrick;
    const std::uint16_t t = bricks_.directory[(bz * bricks_.box_count[1] + by) * bricks_.box_count[0] + bx];
    if (t == kNoBrick) return kNoBrick;
    return bricks_.tables[std::uint32_t{t} * kBrickTableEntries + ((k % e) * e + j % e) * e + i % e];
  }

  // The clearance of a point in coarse voxel (i, j, k) with code `code`, at
  // offsets (lx, ly, lz) in [0, ρ) from the voxel's min corner:
  // code * δ - hd, or the fine lower bound where a brick covers the point
  // and it is larger. `brick_reads` counts the brick lookups.
  std::int32_t PointUm(std::uint8_t code, std::uint32_t i, std::uint32_t j, std::uint32_t k, std::uint32_t lx,
                       std::uint32_t ly, std::uint32_t lz, std::uint32_t& brick_reads) const {
    const std::int32_t coarse = std::int32_t{code} * geometry_.code_step_um - half_diagonal_um_;
    if (std::int32_t{code} > band_limit_) return coarse;  // -1 without bricks
    ++brick_reads;
    return FinePointUm(coarse, BrickOf(i, j, k), lx, ly, lz);
  }

  // max(coarse, the fine bound of brick b at local offsets), coarse when b
  // is kNoBrick. lx, ly, lz < ρ = n ρ_f, so each fine index is below n.
  std::int32_t FinePointUm(std::int32_t coarse, std::uint16_t b, std::uint32_t lx, std::uint32_t ly,
                           std::uint32_t lz) const {
    if (b == kNoBrick) return coarse;
    const std::uint32_t rf = static_cast<std::uint32_t>(bricks_.fine_voxel_um);
    const std::uint32_t n = bricks_.subdivision;
    const std::uint32_t at = std::uint32_t{b} * brick_bytes_ + ((lz / rf) * n + ly / rf) * n + lx / rf;
    const std::int32_t fine = std::int32_t{bricks_.codes[at]} * bricks_.fine_code_step_um - fine_half_diagonal_um_;
    return fine > coarse ? fine : coarse;
  }

 private:
  VoxelGridGeometry geometry_{};
  const std::uint8_t* codes_ = nullptr;
  std::int32_t half_diagonal_um_ = 0;
  BrickGrid bricks_{};
  std::uint32_t brick_bytes_ = 0;  // n^3
  std::int32_t fine_half_diagonal_um_ = 0;
  std::int32_t band_limit_ = -1;  // band_max_code, or -1 without bricks
};

}  // namespace core
