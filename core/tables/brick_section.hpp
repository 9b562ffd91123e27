// The fine bricks' section of a table image (image_format.hpp), for
// ParseTablesImage: not a public header.
#pragma once

#include <cstdint>

#include "core/map/voxel_map.hpp"
#include "core/tables/tables_view.hpp"

namespace core {

// Reads the brick fields of the header and the section at section_offset
// (already checked to lie inside the image) and attaches them to `map`.
// Without bricks every brick field must be 0. Returns kNone, or the fault
// with `at` the refused field's offset: counts above the compile-time
// capacities (kCapacity), n, δ_f, the fine slack, the section's exact size
// or an index of the two-level table out of range (kBadBricks).
ImageFault ReadBrickSection(const std::uint8_t* img, std::uint32_t section_offset, std::uint32_t section_size,
                            VoxelMapView& map, std::uint32_t& at);

}  // namespace core
