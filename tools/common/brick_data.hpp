// The fine bricks of a site map as the generator makes them and the image
// writer lays them out (core/map/brick_grid.hpp, core/tables/image_format.hpp).
#pragma once

#include <cstdint>
#include <vector>

namespace tools {

struct BrickData {
  std::uint32_t subdivision = 0;         // n: ρ_f = ρ / n; 0 without bricks
  std::int32_t fine_code_step_um = 0;    // δ_f
  std::uint8_t band_max_code = 0;        // the largest coarse code of a voxel with a brick
  std::int32_t fine_slack_um = 0;        // measured worst (exact - code δ_f), rounded up
  std::vector<std::uint16_t> directory;  // one per superblock of 4^3 coarse voxels
  std::vector<std::uint16_t> tables;     // 64 per table
  std::vector<std::uint8_t> codes;       // n^3 per brick
  std::uint32_t BrickCount() const {
    const std::uint32_t per = subdivision * subdivision * subdivision;
    return per == 0 ? 0 : static_cast<std::uint32_t>(codes.size() / per);
  }
  std::uint32_t TableCount() const { return static_cast<std::uint32_t>(tables.size() / 64); }
  std::uint64_t SectionBytes() const {
    return BrickCount() == 0 ? 0
                             : 2 * std::uint64_t{directory.size()} + 2 * std::uint64_t{tables.size()} + codes.size();
  }
};

}  // namespace tools
