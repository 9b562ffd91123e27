// Fine bricks of the site map (core/map/brick_grid.hpp): which coarse voxels
// get one, and their exact codes. Part of GenerateSiteMap (site_map.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/map/voxel_map.hpp"
#include "tools/site/site.hpp"

namespace tools::site::detail {

// n = ρ / ρ_f for the grid's fine_voxel, 0 when bricks are off (fine_voxel
// 0, or no obstacle asks for a band). Throws ToolError (key grid.fine_voxel)
// when ρ_f does not divide ρ into 2 to 16 parts at µm resolution.
std::uint32_t FineSubdivision(const Site& site, const core::VoxelGridGeometry& g);

// The band of fine bricks around obstacle o in metres, 0 for none: its
// fine_band_m, else the grid's fine_band for a stencil.
double FineBandM(const Site& site, std::size_t o);

// Bricks for every coarse voxel whose centre lies within band + ρ√3/2 of an
// obstacle that asks for a band (so that they cover every point within the
// band), with codes min(255, floor((m + hd_f - 1 µm) / δ_f)) for a lower
// bound m on the distance from every point of each fine voxel
// (Site::CubeDistanceBelow) and the half-diagonal hd_f the core subtracts;
// 0 where a fine voxel's centre is inside a solid. Bricks inside solid (all codes 0) are dropped,
// and so are those of a stencil's default band without a fine centre with a
// clearance above the soil or in a dig volume (the soil behind a stencil,
// which the bucket never reaches; an explicit fine_band_m keeps those), and
// so are those whose best fine bound (code δ_f - ρ_f√3/2) never beats the
// coarse one (code δ - ρ√3/2): the core takes the better of the two, so
// dropping them changes no value. Identical bricks are stored once, and
// identical tables of the index too. Fills out.bricks,
// out.fine_worst_slack_m, out.fine_candidates and out.brick_voxels.
void GenerateBricks(const Site& site, const std::vector<std::uint8_t>& codes, unsigned threads, SiteMap& out);

}  // namespace tools::site::detail
