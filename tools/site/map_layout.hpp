// The site map's voxel layout (the map grid and its EDT padding), its
// memory budget and the conservative rasterisation of the obstacles into
// it: the first step of GenerateSiteMap (site_map.cpp); not part of the
// site API.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "tools/site/site.hpp"

namespace tools::site::detail {

inline constexpr double kSafetyUm = 1.0;  // absorbs floating-point rounding of the distances

struct Layout {
  core::VoxelGridGeometry g{};
  std::int64_t pad_lo[3] = {0, 0, 0};
  std::int64_t pad_hi[3] = {0, 0, 0};
  std::size_t n[3] = {0, 0, 0};  // padded dims
  double rho_m = 0;
  double delta_m = 0;
  double h_m = 0;         // bound on |point - centre| within a voxel
  double saturate_m = 0;  // distances >= this quantise to 255
  std::uint32_t cap_sq = 0;

  std::size_t MapVoxels() const { return std::size_t{g.nx} * g.ny * g.nz; }
  std::size_t PaddedVoxels() const { return n[0] * n[1] * n[2]; }
  std::size_t PaddedIndex(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return (static_cast<std::size_t>(k) * n[1] + static_cast<std::size_t>(j)) * n[0] + static_cast<std::size_t>(i);
  }
  Vec3 PaddedCentre(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return VoxelCentre(g, i - pad_lo[0], j - pad_lo[1], k - pad_lo[2]);
  }
  std::uint8_t Quantise(double d_m) const {
    const double c = std::floor((d_m * 1e6 - kSafetyUm) / g.code_step_um);
    if (!(c > 0)) return 0;  // also NaN
    return c >= 255 ? std::uint8_t{255} : static_cast<std::uint8_t>(c);
  }
};

Layout MakeLayout(const Site& site, double voxel_m);

// Working memory of the map generation, without the site's data files.
double LayoutBytes(const Layout& l);

// Throws a ToolError naming the finest ρ that fits when the layout and the
// site's data files need more than the budget.
void CheckBudget(const Site& site, const Layout& l, double voxel_m, double budget);

// Occupancy values.
inline constexpr std::uint8_t kNearSolid = 1;     // the solid comes within h of the centre
inline constexpr std::uint8_t kCentreInside = 2;  // the centre is in the solid: distance 0

// Marks in occ (over the padded grid) every voxel whose centre is within h
// of the obstacle, kCentreInside where the centre is in it.
void Rasterise(const Layout& l, const Obstacle& o, std::uint8_t* occ, unsigned threads);

}  // namespace tools::site::detail
