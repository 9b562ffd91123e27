// The brick section of a table image (core/tables/brick_section.hpp): an
// image with bricks parses and its map reads them; each brick field out of
// range is refused with its own fault at its own offset; without bricks
// every brick field must be 0.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/clearance/clearance.hpp"
#include "core/tables/tables_view.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/tables/image_writer.hpp"

namespace {

using core::ImageFault;
namespace off = core::image::offset;

constexpr std::uint32_t kMachineId = 0x5EED1234u;

// A 6 x 5 x 3 map at 12 cm with two bricks of 3^3 (4 cm fine voxels).
tools::ImageContents Contents(bool bricks = true) {
  tools::ImageContents c;
  c.machine_id = kMachineId;
  c.machine_name = "brick-test";
  c.geometry = {6, 5, 3, {0, 0, 0}, 120000, 10000};
  c.codes.assign(6 * 5 * 3, 40);
  c.codes[0] = 2;
  c.codes[(1 * 5 + 4) * 6 + 5] = 3;  // voxel (5, 4, 1)
  tools::ImageLink link;
  link.name = "bucket";
  link.mode = core::LinkMode::kSlippery;
  link.spheres.push_back({{0, 0, 0}, 1000});
  c.links.push_back(link);
  if (!bricks) return c;
  tools::BrickData& b = c.bricks;
  b.subdivision = 3;
  b.fine_code_step_um = 1000;
  b.band_max_code = 3;
  b.fine_slack_um = 900;
  b.directory.assign(2 * 2 * 1, core::kNoBrick);  // ceil(6/4) * ceil(5/4) * ceil(3/4)
  b.directory[0] = 0;                             // superblock (0, 0, 0)
  b.directory[3] = 1;                             // superblock (1, 1, 0)
  b.tables.assign(2 * 64, core::kNoBrick);
  b.tables[0] = 0;                          // voxel (0, 0, 0)
  b.tables[64 + (1 * 16 + 0 * 4 + 1)] = 1;  // voxel (5, 4, 1): local (1, 0, 1)
  for (int n = 0; n < 2 * 27; ++n) b.codes.push_back(static_cast<std::uint8_t>(100 + n));
  return c;
}

void FixCrc(std::vector<std::uint8_t>& img) {
  core::image::WriteU32(img.data() + off::kCrc, core::image::ComputeImageCrc(img.data(), img.size()));
}

ImageFault Refusal(std::vector<std::uint8_t> img, std::size_t at, std::uint32_t value, int width,
                   std::uint32_t& fault_at) {
  if (width == 1) {
    img[at] = static_cast<std::uint8_t>(value);
  } else if (width == 2) {
    core::image::WriteU16(img.data() + at, static_cast<std::uint16_t>(value));
  } else {
    core::image::WriteU32(img.data() + at, value);
  }
  FixCrc(img);
  core::TablesView view{};
  ImageFault fault{};
  const core::Status st = core::ParseTablesImage(img.data(), img.size(), kMachineId, view, fault, fault_at);
  EXPECT_EQ(st, core::ImageFaultStatus(fault));
  if (st != core::Status::kOk) {
    EXPECT_FALSE(view.map.has_bricks());
  }
  return fault;
}

TEST(BrickSection, AnImageWithBricksParsesAndItsMapReadsThem) {
  const std::vector<std::uint8_t> img = tools::BuildTablesImage(Contents());
  core::TablesView view{};
  ImageFault fault{};
  ASSERT_EQ(core::ParseTablesImage(img.data(), img.size(), kMachineId, view, fault), core::Status::kOk)
      << core::ImageFaultName(fault);
  ASSERT_TRUE(view.map.has_bricks());
  EXPECT_EQ(view.info.brick_count, 2u);
  EXPECT_EQ(view.info.brick_table_count, 2u);
  EXPECT_EQ(view.info.fine_slack_um, 900);
  EXPECT_EQ(view.map.bricks().fine_voxel_um, 40000);
  EXPECT_EQ(view.map.BrickOf(0, 0, 0), 0u);
  EXPECT_EQ(view.map.BrickOf(5, 4, 1), 1u);
  EXPECT_EQ(view.map.BrickOf(1, 0, 0), core::kNoBrick);
  // Fine voxel (2, 1, 0) of brick 1: code 100 + 27 + 5 = 132, 132 mm - ceil(√3 * 20 mm).
  core::WorkCounter work;
  const std::int32_t c =
      core::PointClearanceUm(view.map, {5 * 120000 + 2 * 40000 + 3, 4 * 120000 + 40000, 120000}, work);
  EXPECT_EQ(c, 132 * 1000 - 34642);
  EXPECT_EQ(work.brick_reads, 1u);
  // A voxel outside the band reads no brick.
  (void)core::PointClearanceUm(view.map, {130000, 10, 10}, work);
  EXPECT_EQ(work.brick_reads, 1u);
}

// The writer stores the directory only over the box of superblocks that
// name a table; the parsed map reads the same bricks.
TEST(BrickSection, TheDirectoryIsStoredOnlyOverTheSuperblocksWithBricks) {
  tools::ImageContents c = Contents();
  c.bricks.directory[0] = core::kNoBrick;  // only superblock (1, 1, 0) keeps its table
  const std::vector<std::uint8_t> img = tools::BuildTablesImage(c);
  const std::uint32_t section = core::image::ReadU32(img.data() + off::kBricksOffset);
  const std::uint8_t* box = img.data() + section;
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(core::image::ReadU16(box + 2 * a), a < 2 ? 1u : 0u) << a;  // first superblock (1, 1, 0)
    EXPECT_EQ(core::image::ReadU16(box + 6 + 2 * a), 1u) << a;           // one superblock
  }
  EXPECT_EQ(core::image::ReadU32(img.data() + off::kBricksSize), 16u + 2 * 1 + 2 * 128 + 54);
  core::TablesView view{};
  ImageFault fault{};
  ASSERT_EQ(core::ParseTablesImage(img.data(), img.size(), kMachineId, view, fault), core::Status::kOk)
      << core::ImageFaultName(fault);
  EXPECT_EQ(view.map.BrickOf(5, 4, 1), 1u);
  EXPECT_EQ(view.map.BrickOf(0, 0, 0), core::kNoBrick);
  EXPECT_EQ(view.map.BrickOf(3, 3, 2), core::kNoBrick);  // superblock (0, 0, 0), before the box on x and y
  // Bricks that no directory entry names are refused by the writer, with a reason.
  c.bricks.directory[3] = core::kNoBrick;
  try {
    (void)tools::BuildTablesImage(c);
    ADD_FAILURE() << "an image whose bricks no directory entry names was written";
  } catch (const tools::ToolError& e) {
    EXPECT_NE(std::string(e.what()).find("no directory entry names a table"), std::string::npos) << e.what();
  }
}

TEST(BrickSection, EachFieldOutOfRangeIsRefusedAtItsOffset) {
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents());
  const std::uint32_t section = core::image::ReadU32(good.data() + off::kBricksOffset);
  struct Case {
    const char* what;
    std::size_t at;
    std::uint32_t value;
    int width;
    ImageFault fault;
    std::size_t field;
  };
  const Case cases[] = {
      {"brick count above the capacity", off::kBrickCount, core::kMaxBricks + 1, 4, ImageFault::kCapacity,
       off::kBrickCount},
      {"table count above the capacity", off::kBrickTableCount, core::kMaxBrickTables + 1, 4, ImageFault::kCapacity,
       off::kBrickTableCount},
      {"brick count disagrees with the size", off::kBrickCount, 3, 4, ImageFault::kBadBricks, off::kBricksSize},
      {"subdivision 1", off::kBrickSubdivision, 1, 1, ImageFault::kBadBricks, off::kBrickSubdivision},
      {"subdivision 17", off::kBrickSubdivision, 17, 1, ImageFault::kBadBricks, off::kBrickSubdivision},
      {"subdivision 7 does not divide 12 cm", off::kBrickSubdivision, 7, 1, ImageFault::kBadBricks,
       off::kBrickSubdivision},
      {"fine code step 0", off::kFineCodeStepUm, 0, 4, ImageFault::kBadBricks, off::kFineCodeStepUm},
      {"fine slack negative", off::kFineSlackUm, 0xFFFFFFFFu, 4, ImageFault::kBadBricks, off::kFineSlackUm},
      {"fine slack above 255 steps", off::kFineSlackUm, 255 * 1000 + 1, 4, ImageFault::kBadBricks, off::kFineSlackUm},
      {"section size", off::kBricksSize, 16 + 2 * 4 + 2 * 128 + 54 - 1, 4, ImageFault::kBadBricks, off::kBricksSize},
      {"directory box beyond the superblock grid", section + 0, 1, 2, ImageFault::kBadBricks, off::kBricksOffset},
      {"directory box empty on z", section + 10, 0, 2, ImageFault::kBadBricks, off::kBricksSize},
      {"directory box larger than the section", section + 6, 0xFFFF, 2, ImageFault::kBadBricks, off::kBricksSize},
      {"directory box's reserved word", section + 12, 1, 4, ImageFault::kReservedNonzero, section + 12},
      {"directory entry past the tables", section + 16 + 2, 2, 2, ImageFault::kBadBricks, off::kBricksOffset},
      {"table entry past the bricks", section + 16 + 8 + 2 * 5, 2, 2, ImageFault::kBadBricks, off::kBricksOffset},
  };
  for (const Case& c : cases) {
    std::uint32_t at = 0;
    EXPECT_EQ(Refusal(good, c.at, c.value, c.width, at), c.fault) << c.what;
    EXPECT_EQ(at, c.field) << c.what;
  }
}

TEST(BrickSection, WithoutBricksEveryBrickFieldMustBeZero) {
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents(false));
  core::TablesView view{};
  ImageFault fault{};
  ASSERT_EQ(core::ParseTablesImage(good.data(), good.size(), kMachineId, view, fault), core::Status::kOk);
  EXPECT_FALSE(view.map.has_bricks());
  for (const std::size_t at : {off::kBrickTableCount, off::kFineCodeStepUm, off::kFineSlackUm, off::kBricksSize}) {
    std::uint32_t fault_at = 0;
    const ImageFault f = Refusal(good, at, 16, 4, fault_at);
    EXPECT_TRUE(f == ImageFault::kBadBricks || f == ImageFault::kBadSection) << at;
  }
  for (const std::size_t at : {off::kBrickSubdivision, off::kBrickBandCode}) {
    std::uint32_t fault_at = 0;
    EXPECT_EQ(Refusal(good, at, 3, 1, fault_at), ImageFault::kBadBricks) << at;
    EXPECT_EQ(fault_at, off::kBrickCount);
  }
}

TEST(BrickSection, RandomCorruptionNeverReadsOutsideTheImage) {
  // Random bytes of the brick header fields and the section, CRC fixed:
  // every outcome is a status, and an accepted map is read at every voxel
  // and every fine voxel without leaving the image (ASan watches).
  const std::vector<std::uint8_t> good = tools::BuildTablesImage(Contents());
  const std::uint32_t section = core::image::ReadU32(good.data() + off::kBricksOffset);
  std::mt19937 rng(17);
  int accepted = 0;
  for (int n = 0; n < 1000; ++n) {
    std::vector<std::uint8_t> img = good;
    for (int f = 0; f < 1 + n % 3; ++f) {
      const bool header = rng() % 2 == 0;
      const std::size_t at = header ? off::kBricksOffset + rng() % 32 : section + rng() % (good.size() - section);
      img[at] = static_cast<std::uint8_t>(rng());
    }
    FixCrc(img);
    core::TablesView view{};
    ImageFault fault{};
    if (core::ParseTablesImage(img.data(), img.size(), kMachineId, view, fault) != core::Status::kOk) continue;
    ++accepted;
    core::WorkCounter work;
    for (std::int32_t z = 0; z < 3 * 120000; z += 15013) {
      for (std::int32_t y = 0; y < 5 * 120000; y += 15013) {
        for (std::int32_t x = 0; x < 6 * 120000; x += 15013) (void)core::PointClearanceUm(view.map, {x, y, z}, work);
      }
    }
  }
  EXPECT_GT(accepted, 0);
}

}  // namespace
