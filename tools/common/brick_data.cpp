#include "tools/common/brick_data.hpp"

#include <algorithm>
#include <string>

#include "core/map/brick_grid.hpp"
#include "core/tables/image_format.hpp"
#include "tools/common/tool_error.hpp"

namespace tools {

BrickDirectoryBox BrickData::Box(std::uint32_t nx, std::uint32_t ny, std::uint32_t nz) const {
  const std::uint32_t e = core::kBrickSuperblockEdge;
  const std::uint32_t s[3] = {(nx + e - 1) / e, (ny + e - 1) / e, (nz + e - 1) / e};
  if (directory.empty()) return {};  // no bricks
  if (directory.size() != std::size_t{s[0]} * s[1] * s[2]) {
    throw ToolError("", "bricks",
                    "the brick directory has " + std::to_string(directory.size()) + " entries; a map of " +
                        std::to_string(nx) + " x " + std::to_string(ny) + " x " + std::to_string(nz) + " voxels has " +
                        std::to_string(std::size_t{s[0]} * s[1] * s[2]) + " superblocks");
  }
  std::uint32_t lo[3] = {s[0], s[1], s[2]}, hi[3] = {0, 0, 0};
  std::size_t at = 0;
  for (std::uint32_t z = 0; z < s[2]; ++z) {
    for (std::uint32_t y = 0; y < s[1]; ++y) {
      for (std::uint32_t x = 0; x < s[0]; ++x, ++at) {
        if (directory[at] == core::kNoBrick) continue;
        const std::uint32_t v[3] = {x, y, z};
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::min(lo[a], v[a]);
          hi[a] = std::max(hi[a], v[a] + 1);
        }
      }
    }
  }
  BrickDirectoryBox box;
  if (hi[0] == 0) return box;  // no table: no bricks
  for (int a = 0; a < 3; ++a) {
    box.first[a] = lo[a];
    box.count[a] = hi[a] - lo[a];
  }
  box.entries.reserve(std::size_t{box.count[0]} * box.count[1] * box.count[2]);
  for (std::uint32_t z = lo[2]; z < hi[2]; ++z) {
    for (std::uint32_t y = lo[1]; y < hi[1]; ++y) {
      for (std::uint32_t x = lo[0]; x < hi[0]; ++x) {
        box.entries.push_back(directory[(std::size_t{z} * s[1] + y) * s[0] + x]);
      }
    }
  }
  return box;
}

std::uint64_t BrickData::SectionBytes(const BrickDirectoryBox& box) const {
  if (BrickCount() == 0) return 0;
  return core::image::kBrickBoxBytes + 2 * std::uint64_t{box.entries.size()} + 2 * std::uint64_t{tables.size()} +
         codes.size();
}

}  // namespace tools
