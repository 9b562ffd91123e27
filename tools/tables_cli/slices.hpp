// Pictures of the voxel distance map: one axis-normal slice as a PGM (grey
// = code, one pixel a voxel) or an SVG (the same, scaled, with obstacle
// voxels in red, a title and axis labels) that a person can look at.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/map/voxel_map.hpp"

namespace tools::tables_cli {

struct Slice {
  int axis = 2;           // normal: 0 x, 1 y, 2 z
  std::size_t index = 0;  // voxel index along the normal
  double coord_m = 0;     // world coordinate of the slice's voxel centres
  std::size_t width = 0, height = 0;
  char h_axis = 'x', v_axis = 'y';
  double h0_m = 0, v0_m = 0;  // world coordinates of the picture's lower-left corner
  double rho_m = 0, delta_m = 0;
  std::vector<std::uint8_t> codes;  // row-major, top row (largest v) first
};

Slice ExtractSlice(const core::VoxelMapView& map, int axis, std::size_t index);
std::string SliceStem(int axis, std::size_t index);  // "slice_z_047"
std::string SliceToPgm(const Slice& s);
std::string SliceToSvg(const Slice& s);

}  // namespace tools::tables_cli
