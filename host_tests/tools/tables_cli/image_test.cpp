// The table image the tools write, read back by the core's own parser (the
// check the firmware runs at boot): a generated map round-trips bit for
// bit, and every single-bit flip, every truncation, a wrong version and
// another machine's identity are refused.
#include <gtest/gtest.h>

#include <cstring>

#include "core/tables/tables_view.hpp"
#include "tools/site/site.hpp"
#include "tools/tables/image_writer.hpp"
#include "tools/tables_cli/slices.hpp"

namespace {

constexpr std::uint32_t kMachineId = 0x5EED1234u;

tools::site::SiteMap SmallMap() {
  const std::string json = R"({"format": "stickslip-site/1", "name": "img",
    "grid": {"origin": [-0.9, -0.6, -0.3], "extent": [1.2, 0.9, 0.6], "voxel": 0.15, "code_step": 0.01},
    "machine": {"position": [0, 0, 0]},
    "obstacles": [{"type": "box", "position": [0.1, 0, 0], "size": [0.3, 0.3, 0.3]}]})";
  const auto site = tools::site::ParseSite(json, "img.json", "");
  return tools::site::GenerateSiteMap(site, tools::site::MapOptions{});
}

tools::ImageContents Contents(const tools::site::SiteMap& map) {
  tools::ImageContents c;
  c.machine_id = kMachineId;
  c.machine_name = "test-machine";
  c.site_id = 0xABCD0001u;
  c.geometry = map.geometry;
  c.codes = map.codes;
  tools::ImageLink a{"arm", core::LinkMode::kSticky, {{{1000, 2000, 3000}, 50000}, {{-1000, 0, 0}, 70000}}};
  tools::ImageLink b{"bucket", core::LinkMode::kSlippery, {{{0, 0, 0}, 100000}}};
  c.links = {a, b};
  c.suggested_k_um = 100000;
  c.map_slack_um = static_cast<std::int32_t>(std::ceil(map.worst_slack_m * 1e6));
  c.sphere_beta_um = 90000;
  return c;
}

// The parser needs 4-byte alignment, as the flash section gives it.
struct Aligned {
  explicit Aligned(const std::vector<std::uint8_t>& bytes) : words((bytes.size() + 3) / 4 + 1), size(bytes.size()) {
    if (!bytes.empty()) std::memcpy(words.data(), bytes.data(), bytes.size());
  }
  const std::uint8_t* data() const { return reinterpret_cast<const std::uint8_t*>(words.data()); }
  std::vector<std::uint32_t> words;
  std::size_t size;
};

core::ImageFault Parse(const std::vector<std::uint8_t>& bytes, std::uint32_t id, core::TablesView* out = nullptr) {
  const Aligned a(bytes);
  core::TablesView view{};
  core::ImageFault fault = core::ImageFault::kNone;
  const core::Status st = core::ParseTablesImage(a.data(), a.size, id, view, fault);
  EXPECT_EQ(st == core::Status::kOk, fault == core::ImageFault::kNone);
  if (out != nullptr) *out = view;
  return fault;
}

TEST(TablesImage, GeneratedMapRoundTripsThroughTheCoreParser) {
  const auto map = SmallMap();
  const auto c = Contents(map);
  const auto img = tools::BuildTablesImage(c);
  const Aligned a(img);
  core::TablesView view{};
  core::ImageFault fault{};
  ASSERT_EQ(core::ParseTablesImage(a.data(), a.size, kMachineId, view, fault), core::Status::kOk)
      << core::ImageFaultName(fault);
  const auto& g = view.map.geometry();
  EXPECT_EQ(g.nx, map.geometry.nx);
  EXPECT_EQ(g.ny, map.geometry.ny);
  EXPECT_EQ(g.nz, map.geometry.nz);
  EXPECT_EQ(g.origin_um, (core::Vec3Um{-900000, -600000, -300000}));
  EXPECT_EQ(g.voxel_um, 150000);
  EXPECT_EQ(g.code_step_um, 10000);
  ASSERT_EQ(view.map.voxel_count(), map.codes.size());
  EXPECT_EQ(std::memcmp(view.map.codes(), map.codes.data(), map.codes.size()), 0);
  EXPECT_EQ(view.info.site_id, 0xABCD0001u);
  EXPECT_EQ(view.info.suggested_k_um, 100000);
  EXPECT_EQ(view.info.map_slack_um, c.map_slack_um);
  EXPECT_STREQ(view.info.machine_name, "test-machine");
  ASSERT_EQ(view.model.link_count, 2u);
  EXPECT_EQ(view.model.links[1].mode, core::LinkMode::kSlippery);
  EXPECT_EQ(view.model.links[0].spheres[1].radius_um, 70000);
  EXPECT_STREQ(view.link_names[1], "bucket");
  // The map reads as the generator meant: inside the box is 0, far is >0.
  EXPECT_EQ(view.map.CodeAtPoint({100000, 0, 0}), 0);
  EXPECT_GT(view.map.CodeAtPoint({-800000, -500000, -200000}), 0);
}

TEST(TablesImage, EverySingleBitFlipIsRefused) {
  const auto img = tools::BuildTablesImage(Contents(SmallMap()));
  ASSERT_EQ(Parse(img, kMachineId), core::ImageFault::kNone);
  std::size_t refused = 0;
  for (std::size_t byte = 0; byte < img.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      auto bad = img;
      bad[byte] = static_cast<std::uint8_t>(bad[byte] ^ (1u << bit));
      const core::ImageFault f = Parse(bad, kMachineId);
      ASSERT_NE(f, core::ImageFault::kNone) << "flip of byte " << byte << " bit " << bit << " accepted";
      ++refused;
    }
  }
  EXPECT_EQ(refused, img.size() * 8);
}

TEST(TablesImage, TruncationsAreRefused) {
  const auto img = tools::BuildTablesImage(Contents(SmallMap()));
  for (std::size_t n = 0; n < img.size(); ++n) {
    const std::vector<std::uint8_t> cut(img.begin(), img.begin() + static_cast<std::ptrdiff_t>(n));
    ASSERT_EQ(Parse(cut, kMachineId), core::ImageFault::kTruncated) << "length " << n;
  }
}

TEST(TablesImage, WrongVersionIsRefusedEvenWithAValidCrc) {
  auto img = tools::BuildTablesImage(Contents(SmallMap()));
  core::image::WriteU16(img.data() + core::image::offset::kVersion, core::image::kFormatVersion + 1);
  core::image::WriteU32(img.data() + core::image::offset::kCrc, core::image::ComputeImageCrc(img.data(), img.size()));
  EXPECT_EQ(Parse(img, kMachineId), core::ImageFault::kBadVersion);
}

TEST(TablesImage, AnotherMachinesIdentityIsRefused) {
  const auto img = tools::BuildTablesImage(Contents(SmallMap()));
  EXPECT_EQ(Parse(img, kMachineId + 1), core::ImageFault::kWrongMachine);
  EXPECT_EQ(Parse(img, core::kAnyMachine), core::ImageFault::kNone);
  auto other = Contents(SmallMap());
  other.machine_id = 0x0BADF00Du;
  EXPECT_EQ(Parse(tools::BuildTablesImage(other), kMachineId), core::ImageFault::kWrongMachine);
}

TEST(Slices, PgmAndSvgShowTheMap) {
  const auto map = SmallMap();
  auto view = core::VoxelMapView::Create(map.geometry, map.codes.data(), map.codes.size());
  ASSERT_TRUE(view.ok());
  const auto s = tools::tables_cli::ExtractSlice(view.value(), 2, map.geometry.nz / 2);
  EXPECT_EQ(s.width, map.geometry.nx);
  EXPECT_EQ(s.height, map.geometry.ny);
  const std::string pgm = tools::tables_cli::SliceToPgm(s);
  EXPECT_EQ(pgm.rfind("P5\n", 0), 0u);
  EXPECT_EQ(pgm.size() - pgm.find("\n255\n") - 5, s.width * s.height);
  // Row 0 of the picture is the largest y: the slice is not upside down.
  const std::size_t j_top = map.geometry.ny - 1, k = map.geometry.nz / 2;
  EXPECT_EQ(s.codes[3], map.codes[(k * map.geometry.ny + j_top) * map.geometry.nx + 3]);
  const std::string svg = tools::tables_cli::SliceToSvg(s);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("#b02020"), std::string::npos);  // the box shows as obstacle
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(tools::tables_cli::SliceStem(2, 7), "slice_z_007");
}

}  // namespace
