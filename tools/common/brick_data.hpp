// The fine bricks of a site map as the generator makes them and the image
// writer lays them out (core/map/brick_grid.hpp, core/tables/image_format.hpp).
#pragma once

#include <cstdint>
#include <vector>

namespace tools {

// The directory as an image stores it: only the box of superblocks that
// name a table (core/tables/image_format.hpp).
struct BrickDirectoryBox {
  std::uint32_t first[3] = {0, 0, 0};  // superblocks, per axis
  std::uint32_t count[3] = {0, 0, 0};
  std::vector<std::uint16_t> entries;  // count[0] * count[1] * count[2], x fastest
};

struct BrickData {
  std::uint32_t subdivision = 0;         // n: ρ_f = ρ / n; 0 without bricks
  std::int32_t fine_code_step_um = 0;    // δ_f
  std::uint8_t band_max_code = 0;        // the largest coarse code of a voxel with a brick
  std::int32_t fine_slack_um = 0;        // measured worst (exact - code δ_f), rounded up
  std::vector<std::uint16_t> directory;  // one per superblock of 4^3 coarse voxels of the whole map
  std::vector<std::uint16_t> tables;     // 64 per table
  std::vector<std::uint8_t> codes;       // n^3 per brick
  std::uint32_t BrickCount() const {
    const std::uint32_t per = subdivision * subdivision * subdivision;
    return per == 0 ? 0 : static_cast<std::uint32_t>(codes.size() / per);
  }
  std::uint32_t TableCount() const { return static_cast<std::uint32_t>(tables.size() / 64); }
  // The box of the superblocks that name a table, on a map of nx * ny * nz
  // coarse voxels (empty without a directory); throws ToolError if the
  // directory does not match that map.
  BrickDirectoryBox Box(std::uint32_t nx, std::uint32_t ny, std::uint32_t nz) const;
  // The image's brick section with that box: box record, boxed directory,
  // tables, codes.
  std::uint64_t SectionBytes(const BrickDirectoryBox& box) const;
};

}  // namespace tools
