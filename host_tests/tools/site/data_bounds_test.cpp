// Data files are hostile input like the JSON: a huge or non-finite
// coordinate, height or vertex is refused with its file and line (or
// triangle), and header sizes are checked against what the file holds and
// against the memory budget before anything is reserved.
#include <gtest/gtest.h>

#include <cstring>

#include "site_test_support.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/site/grid_files.hpp"
#include "tools/site/site.hpp"

namespace {

using namespace site_test;
using tools::site::ParseSite;

std::string SiteWith(const std::string& obstacles, const std::string& soil = "") {
  return std::string(R"({"format": "stickslip-site/1", "grid": {"origin": [-2, -2, -2], "extent": [4, 4, 4], )") +
         R"("voxel": 0.15}, "machine": {"position": [0, 0, 0]}, )" + soil + R"("obstacles": [)" + obstacles + "]}";
}

// The message of loading the site (empty if it loads).
std::string LoadError(const TempDir& dir, const std::string& json, double budget = 2e9) {
  try {
    (void)ParseSite(json, dir.dir() + "/s.json", dir.dir(), budget);
  } catch (const tools::ToolError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

std::vector<std::uint8_t> BinaryBox(float far_coordinate, std::size_t far_triangle) {
  tools::mesh::Mesh m;
  m.triangles = BoxTriangles({0, 0, 0}, {1, 1, 1}, {{0, 0, 0}, {0, 0, 0}});
  std::vector<std::uint8_t> bytes = tools::mesh::BinaryStl(m);
  // Vertex a.y of the chosen triangle (record: normal, a, b, c, attribute).
  std::memcpy(bytes.data() + 84 + 50 * far_triangle + 12 + 4, &far_coordinate, 4);
  return bytes;
}

TEST(DataBounds, HugeOrNonFiniteXyzCoordinatesNameTheirLine) {
  const TempDir dir;
  dir.Write("huge.xyz", "0 0 0\n1 1e300 0\n");
  dir.Write("far.xyz", "0 0 0\n0 0 0\n20000 0 0\n");
  dir.Write("inf.xyz", "0 0 0\ninf 0 0\n");
  dir.Write("scaled.xyz", "0 0 0\n2e9 0 0\n");  // 2000 km in mm is still too far
  EXPECT_HAS(LoadError(dir, SiteWith(R"({"type": "point_cloud", "file": "huge.xyz"})")),
             "huge.xyz: line 2: coordinate y = \"1e300\" is out of range: expected within ±10000 m");
  EXPECT_HAS(LoadError(dir, SiteWith(R"({"type": "point_cloud", "file": "far.xyz"})")), "far.xyz: line 3");
  EXPECT_HAS(LoadError(dir, SiteWith(R"({"type": "point_cloud", "file": "inf.xyz"})")),
             "inf.xyz: line 2: expected a number for x");
  EXPECT_HAS(LoadError(dir, SiteWith(R"({"type": "point_cloud", "file": "scaled.xyz", "scale": 0.001})")),
             "scaled.xyz: line 2: coordinate x = \"2e9\" (times scale 0.001) is out of range");
}

TEST(DataBounds, HugeAscHeightsAndFootprintsNameTheirLine) {
  const TempDir dir;
  const std::string hdr = "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 0.5\n";
  dir.Write("huge.asc", hdr + "0 0 0\n0 1e300 0\n");
  dir.Write("far.asc", "ncols 3\nnrows 2\nxllcorner 1e300\nyllcorner 0\ncellsize 0.5\n0 0 0\n0 0 0\n");
  dir.Write("wide.asc", "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 9000\n0 0 0\n0 0 0\n");
  EXPECT_HAS(LoadError(dir, SiteWith(R"({"type": "heightfield", "file": "huge.asc"})")),
             "huge.asc: line 7: height \"1e300\" at sample 4 is out of range");
  EXPECT_HAS(LoadError(dir, SiteWith("", R"("soil": {"heightfield": "huge.asc"}, )")), "huge.asc: line 7");
  EXPECT_HAS(LoadError(dir, SiteWith(R"({"type": "heightfield", "file": "far.asc"})")),
             "far.asc: line 5: the grid's samples span x");
  EXPECT_HAS(LoadError(dir, SiteWith(R"({"type": "heightfield", "file": "wide.asc"})")),
             "wide.asc: line 5: the grid's samples span x = 4500 to 22500 m");
}

TEST(DataBounds, HugeStlVerticesNameTheirTriangleOrLine) {
  const TempDir dir;
  dir.WriteBytes("far.stl", BinaryBox(1e30f, 3));
  EXPECT_HAS(LoadError(dir, SiteWith(R"({"type": "mesh", "file": "far.stl"})")),
             "far.stl: triangle 3 (byte offset 234): vertex (0, 1.0000000150474662e+30, 1) is out of range");
  // Within range in the file's millimetres, out of range once scaled up.
  dir.WriteBytes("km.stl", BinaryBox(20.0f, 0));
  EXPECT_HAS(LoadError(dir, SiteWith(R"({"type": "mesh", "file": "km.stl", "scale": 1000})")),
             "km.stl: triangle 0 (byte offset 84): vertex (0, 20, 0) (times scale 1000) is out of range");
  tools::mesh::Mesh m;
  m.triangles = BoxTriangles({0, 0, 0}, {1, 1, 1}, {{0, 0, 0}, {0, 0, 0}});
  std::string text = tools::mesh::AsciiStl(m);
  const std::size_t at = text.find("vertex 1 ");
  text.replace(at, 9, "vertex 1e30 ");
  dir.Write("far_ascii.stl", text);
  const std::string lines_before = text.substr(0, at);
  const std::size_t line = static_cast<std::size_t>(std::count(lines_before.begin(), lines_before.end(), '\n')) + 1;
  EXPECT_HAS(LoadError(dir, SiteWith(R"({"type": "mesh", "file": "far_ascii.stl"})")),
             "far_ascii.stl: line " + std::to_string(line) + ": malformed ASCII STL: vertex (1e+30");
}

// A 70-byte grid asking for 10^10 samples: refused from its header, with
// the file and line, before any memory is reserved (ASan would abort an
// 80 GB reservation).
TEST(DataBounds, AscHeaderCannotAskForMoreThanTheFileHolds) {
  const TempDir dir;
  const std::string text = "ncols 100000\nnrows 100000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3 4\n";
  dir.Write("big.asc", text);
  const std::string msg = LoadError(dir, SiteWith(R"({"type": "heightfield", "file": "big.asc"})"));
  EXPECT_HAS(msg, "big.asc: line 2: truncated grid: expected ncols x nrows = 100000 x 100000 = 10000000000 values");
  EXPECT_HAS(msg, "check ncols and nrows");
  EXPECT_HAS(LoadError(dir, SiteWith("", R"("soil": {"heightfield": "big.asc"}, )")), "big.asc: line 2");
}

TEST(DataBounds, DataFilesCountAgainstTheMemoryBudget) {
  const TempDir dir;
  std::string asc = "ncols 100\nnrows 100\nxllcorner -1\nyllcorner -1\ncellsize 0.02\n";
  for (int r = 0; r < 100; ++r) {
    for (int c = 0; c < 100; ++c) asc += c + 1 < 100 ? "0.5 " : "0.5\n";
  }
  dir.Write("terrain.asc", asc);
  // 10^4 samples at 200 B: 2 MB.
  EXPECT_HAS(LoadError(dir, SiteWith(R"({"type": "heightfield", "file": "terrain.asc"})"), 1e6),
             "terrain.asc: line 2: ncols x nrows = 10000 samples need about 2.0 MB of working memory, over what is "
             "left of the memory budget");
  std::string xyz;
  for (int i = 0; i < 50; ++i) xyz += "0.1 0.2 0.3\n";
  dir.Write("cloud.xyz", xyz);
  EXPECT_HAS(LoadError(dir, SiteWith(R"({"type": "point_cloud", "file": "cloud.xyz"})"), 1000),
             "cloud.xyz: line 11: more than 10 points");
  tools::mesh::Mesh m;
  m.triangles = BoxTriangles({0, 0, 0}, {1, 1, 1}, {{0, 0, 0}, {0, 0, 0}});
  dir.WriteBytes("box.stl", tools::mesh::BinaryStl(m));
  EXPECT_HAS(LoadError(dir, SiteWith(R"({"type": "mesh", "file": "box.stl"})"), 3000),
             "box.stl: 12 triangles need about");
  // Several files share one budget: each fits alone, not both together.
  EXPECT_EQ(LoadError(dir, SiteWith(R"({"type": "heightfield", "file": "terrain.asc"})"), 2.003e6), "");
  EXPECT_HAS(LoadError(dir,
                       SiteWith(R"({"type": "heightfield", "file": "terrain.asc"}, )"
                                R"({"type": "point_cloud", "file": "cloud.xyz"})"),
                       2.003e6),
             "cloud.xyz: line");

  // The map's budget counts the data files too.
  const auto site =
      ParseSite(SiteWith(R"({"type": "heightfield", "file": "terrain.asc"})"), dir.dir() + "/s.json", dir.dir());
  EXPECT_DOUBLE_EQ(site.data_bytes, 2e6);
  const double map_and_data = tools::site::EstimateMapBytes(site, 0.15);
  EXPECT_GT(map_and_data, site.data_bytes);
  tools::site::MapOptions opt;
  opt.memory_budget_bytes = map_and_data - 1;
  EXPECT_THROW((void)tools::site::GenerateSiteMap(site, opt), tools::ToolError);
  opt.memory_budget_bytes = 1e6;
  try {
    (void)tools::site::GenerateSiteMap(site, opt);
    FAIL();
  } catch (const tools::ToolError& e) {
    EXPECT_HAS(e.what(), "the site's data files alone hold about");
  }
  opt.memory_budget_bytes = map_and_data;
  EXPECT_NO_THROW((void)tools::site::GenerateSiteMap(site, opt));
}

// A binary STL whose triangle count disagrees with its size is refused,
// whichever way, with the counts and the file.
TEST(DataBounds, BinaryStlCountMustMatchItsSize) {
  const TempDir dir;
  std::vector<std::uint8_t> bytes = BinaryBox(1.0f, 0);
  const std::uint32_t huge = 0xFFFFFFFFu, small = 2;
  std::memcpy(bytes.data() + 80, &huge, 4);
  dir.WriteBytes("claims_more.stl", bytes);
  EXPECT_HAS(LoadError(dir, SiteWith(R"({"type": "mesh", "file": "claims_more.stl"})")),
             "claims_more.stl: triangle 12 (byte offset 684): truncated binary STL: the header declares 4294967295 "
             "triangles");
  std::memcpy(bytes.data() + 80, &small, 4);
  dir.WriteBytes("claims_less.stl", bytes);
  EXPECT_HAS(LoadError(dir, SiteWith(R"({"type": "mesh", "file": "claims_less.stl"})")),
             "claims_less.stl: byte offset 184: malformed binary STL: the header declares 2 triangles");
}

}  // namespace
