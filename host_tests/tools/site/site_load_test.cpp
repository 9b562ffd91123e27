// The site format's strictness: every bad input is a ToolError that names
// the file, the key (or line), what was expected and what was found.
#include <gtest/gtest.h>

#include "site_test_support.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/site/grid_files.hpp"
#include "tools/site/site.hpp"

#ifndef STICKSLIP_SOURCE_DIR
#error "STICKSLIP_SOURCE_DIR must point at the repository"
#endif

namespace {

using namespace site_test;
using tools::site::LoadSite;
using tools::site::ParseSite;

const std::string kHead =
    R"({"format": "stickslip-site/1", "grid": {"origin": [0, 0, 0], "extent": [4, 4, 3], "voxel": 0.25}, "machine": {"position": [2, 2, 0]}})";

std::string With(const std::string& extra) { return kHead.substr(0, kHead.size() - 1) + ", " + extra + "}"; }

// Loads and returns the error message ("" when it loads).
std::string Error(const std::string& json, const TempDir& dir) {
  try {
    (void)ParseSite(json, dir.dir() + "/s.json", dir.dir());
  } catch (const tools::ToolError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

TEST(SiteLoad, MinimalSiteHasDefaults) {
  TempDir dir;
  const auto site = ParseSite(kHead, dir.dir() + "/s.json", dir.dir());
  EXPECT_EQ(site.name, "s");
  EXPECT_DOUBLE_EQ(site.grid.code_step_m, 0.016);
  EXPECT_DOUBLE_EQ(site.soil.SurfaceZ(1, 1), 0.0);
  EXPECT_FALSE(site.has_suggested_k);
  EXPECT_TRUE(site.obstacles.empty());
  EXPECT_NE(site.site_id, 0u);
  const auto g = tools::site::GridGeometry(site.grid);
  EXPECT_EQ(g.nx, 16);
  EXPECT_EQ(g.nz, 12);
  EXPECT_EQ(g.voxel_um, 250000);
  EXPECT_EQ(g.code_step_um, 16000);
}

TEST(SiteLoad, UnknownKeysNameTheirPath) {
  TempDir dir;
  EXPECT_HAS(Error(With(R"("colour": 3)"), dir), "s.json: colour: unknown key");
  EXPECT_HAS(Error(With(R"("obstacles": [{"type": "box", "position": [1, 1, 1], "size": [1, 1, 1]},
                                         {"type": "box", "position": [1, 1, 1], "sise": [1, 1, 1]}])"),
                   dir),
             "obstacles[1].sise: unknown key");
  EXPECT_HAS(Error(With(R"("soil": {"surface": 0})"), dir), "soil.surface: unknown key");
}

TEST(SiteLoad, WrongTypesAndRangesSayExpectedAndFound) {
  TempDir dir;
  std::string e = Error(
      R"({"format": "stickslip-site/1", "grid": {"origin": [0, 0, 0], "extent": [4, 4, 3], "voxel": "fine"}, "machine": {"position": [0, 0, 0]}})",
      dir);
  EXPECT_HAS(e, "grid.voxel");
  EXPECT_HAS(e, "expected a number");
  EXPECT_HAS(e, "string \"fine\"");
  e = Error(
      R"({"format": "stickslip-site/1", "grid": {"origin": [0, 0, 0], "extent": [4, 4, 3], "voxel": 0}, "machine": {"position": [0, 0, 0]}})",
      dir);
  EXPECT_HAS(e, "grid.voxel: out of range");
  EXPECT_HAS(e, "found 0");
  e = Error(With(R"("obstacles": [{"type": "cylinder", "position": [1, 1, 1], "radius": -1, "length": 1}])"), dir);
  EXPECT_HAS(e, "obstacles[0].radius: out of range");
  e = Error(With(R"("obstacles": [{"type": "box", "position": [1, "a", 1], "size": [1, 1, 1]}])"), dir);
  EXPECT_HAS(e, "obstacles[0].position[1]");
  e = Error(With(R"("obstacles": [{"type": "sphere", "position": [1, 1, 1]}])"), dir);
  EXPECT_HAS(e, "obstacles[0].type");
  EXPECT_HAS(e, "\"sphere\"");
  e = Error(With(R"("obstacles": [{"type": "box", "size": [1, 1, 1]}])"), dir);
  EXPECT_HAS(e, "obstacles[0].position: missing required key");
  e = Error(
      With(
          R"("obstacles": [{"type": "box", "position": [1, 1, 1], "size": [1, 1, 1], "rpy_deg": [0, 0, 1], "heading_deg": 3}])"),
      dir);
  EXPECT_HAS(e, "either rpy_deg or heading_deg");
  e = Error(
      With(
          R"("obstacles": [{"type": "corner", "position": [1, 1, 1], "length": 1, "width": 1, "depth": 1, "height": -2}])"),
      dir);
  EXPECT_HAS(e, "obstacles[0].height");
  e = Error(R"({"format": "stickslip-site/2", "grid": {}, "machine": {}})", dir);
  EXPECT_HAS(e, "format: expected \"stickslip-site/1\"");
  e = Error(R"({"format": "stickslip-site/1", "grid": {"origin": [0, 0, 0], "extent": [4, 4, 3], "voxel": 0.25}})",
            dir);
  EXPECT_HAS(e, "machine: missing required key");
  e = Error(R"({"format": "stickslip-site/1",
  "grid": [1]})",
            dir);
  EXPECT_HAS(e, "grid: expected an object");
  e = Error("{\"format\": \"stickslip-site/1\",\n  \"grid\": {,}}", dir);
  EXPECT_HAS(e, "line 2");
  e = Error(With(R"("suggested_k": 0.0005)"), dir);
  EXPECT_HAS(e, "suggested_k: expected 0 (none) or 0.001 m to 5 m");
  e = Error(With(R"("suggested_k": 6)"), dir);
  EXPECT_HAS(e, "suggested_k: out of range");
  e = Error(With(R"("soil": {"surface_z": 0, "heightfield": "a.asc"})"), dir);
  EXPECT_HAS(e, "exactly one of surface_z or heightfield");
}

TEST(SiteLoad, GridThatTheImageCannotHold) {
  TempDir dir;
  const std::string e = Error(
      R"({"format": "stickslip-site/1", "grid": {"origin": [0, 0, 0], "extent": [100, 4, 3], "voxel": 0.001}, "machine": {"position": [0, 0, 0]}})",
      dir);
  EXPECT_HAS(e, "grid.extent");
  EXPECT_HAS(e, "65535");
}

TEST(SiteLoad, MissingFilesNameTheKey) {
  TempDir dir;
  std::string e = Error(With(R"("obstacles": [{"type": "mesh", "file": "nothere.stl"}])"), dir);
  EXPECT_HAS(e, "obstacles[0].file: no such file");
  EXPECT_HAS(e, "nothere.stl");
  e = Error(With(R"("soil": {"heightfield": "ground.asc"})"), dir);
  EXPECT_HAS(e, "soil.heightfield: no such file");
  EXPECT_HAS(Error(With(R"("obstacles": [{"type": "point_cloud", "file": ""}])"), dir), "expected a file name");
}

TEST(SiteLoad, MeshesAreRepairedOrRefused) {
  TempDir dir;
  tools::mesh::Mesh open;
  open.triangles = BoxTriangles({0, 0, 0}, {1, 1, 1}, {});
  open.triangles.pop_back();  // a hole: capped, and reported
  dir.Write("open.stl", tools::mesh::AsciiStl(open));
  const auto capped =
      ParseSite(With(R"("obstacles": [{"type": "mesh", "file": "open.stl"}])"), dir.dir() + "/s.json", dir.dir());
  EXPECT_TRUE(capped.obstacles[0]->Inside({0.9, 0.5, 0.1}));
  EXPECT_NEAR(capped.obstacles[0]->Distance({0.5, 0.5, -1}), 1.0, 1e-9);
  EXPECT_HAS(capped.obstacles[0]->Describe(), "1 holes (3 edges) capped");
  EXPECT_HAS(Error(With(R"("obstacles": [{"type": "mesh", "file": "open.stl", "thickness": 0.1}])"), dir),
             "obstacles[0].thickness: only a sheet");
  EXPECT_HAS(Error(With(R"("obstacles": [{"type": "mesh", "file": "open.stl", "up": "x"}])"), dir), "obstacles[0].up");
  tools::mesh::Mesh closed;
  closed.triangles = BoxTriangles({0, 0, 0}, {1, 1, 1}, {});
  auto bytes = tools::mesh::BinaryStl(closed);
  bytes.resize(bytes.size() - 20);  // truncated
  dir.WriteBytes("cut.stl", bytes);
  std::string e = Error(With(R"("obstacles": [{"type": "mesh", "file": "cut.stl"}])"), dir);
  EXPECT_HAS(e, "cut.stl");
  dir.Write("bad.stl", "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 zero\n");
  e = Error(With(R"("obstacles": [{"type": "mesh", "file": "bad.stl"}])"), dir);
  EXPECT_HAS(e, "bad.stl");
  EXPECT_HAS(e, "line 4");
  // And a closed one loads, posed and scaled (mm to m).
  tools::mesh::Mesh mm;
  mm.triangles = BoxTriangles({0, 0, 0}, {1000, 1000, 1000}, {});
  dir.Write("mm.stl", tools::mesh::AsciiStl(mm));
  const auto site =
      ParseSite(With(R"("obstacles": [{"type": "mesh", "file": "mm.stl", "scale": 0.001, "position": [1, 1, 1]}])"),
                dir.dir() + "/s.json", dir.dir());
  EXPECT_TRUE(site.obstacles[0]->Inside({1.5, 1.5, 1.5}));
  EXPECT_NEAR(site.obstacles[0]->Distance({3, 1.5, 1.5}), 1.0, 1e-9);
  // An inside-out (but closed) mesh is turned around, not read as its
  // complement.
  tools::mesh::Mesh inverted;
  inverted.triangles = BoxTriangles({0, 0, 0}, {1, 1, 1}, {});
  for (auto& t : inverted.triangles) std::swap(t.b, t.c);
  dir.Write("inv.stl", tools::mesh::AsciiStl(inverted));
  const auto inv =
      ParseSite(With(R"("obstacles": [{"type": "mesh", "file": "inv.stl"}])"), dir.dir() + "/s.json", dir.dir());
  EXPECT_TRUE(inv.obstacles[0]->Inside({0.5, 0.5, 0.5}));
  EXPECT_FALSE(inv.obstacles[0]->Inside({1.5, 0.5, 0.5}));
  EXPECT_NEAR(inv.obstacles[0]->Distance({2, 0.5, 0.5}), 1.0, 1e-9);
}

TEST(AscGrid, ParsesHeaderVariantsAndRejectsBadFilesWithLines) {
  using tools::site::ParseAscGrid;
  auto g = ParseAscGrid("NCOLS 3\nnrows 2\nxllcenter 10\nYLLCORNER 20\ncellsize 2\n1 2 3\n4 5 6\n", "a.asc");
  EXPECT_EQ(g.cols, 3u);
  EXPECT_DOUBLE_EQ(g.x0, 10);
  EXPECT_DOUBLE_EQ(g.y0, 21);
  EXPECT_DOUBLE_EQ(g.Sample(0, 1), 1);  // north row first
  EXPECT_DOUBLE_EQ(g.Sample(2, 0), 6);
  auto err = [](const std::string& text) {
    try {
      (void)ParseAscGrid(text, "g.asc");
    } catch (const tools::ToolError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string hdr = "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n";
  EXPECT_HAS(err(hdr + "1 2 3\n4 x 6\n"), "g.asc: line 7: expected a height, found \"x\"");
  EXPECT_HAS(err(hdr + "1 2 3\n4 5\n"), "g.asc: line 2: truncated grid: expected ncols x nrows = 3 x 2 = 6 values");
  EXPECT_HAS(err(hdr + "1 2 3\n4 5 \n"), "truncated grid: expected ncols x nrows = 6 values, found 5");
  EXPECT_HAS(err(hdr + "1 2 3\n4 5 6 7\n"), "line 7: more than");
  EXPECT_HAS(err(hdr + "NODATA_value -9999\n1 2 3\n4 -9999 6\n"), "line 8: NODATA");
  EXPECT_HAS(err("ncols 3\nrows 2\n"), "line 2: unknown ESRI ASCII grid header key \"rows\"");
  EXPECT_HAS(err("ncols 3\nnrows 2\nxllcorner 0\ncellsize 1\n1 2 3\n4 5 6\n"), "yllcorner or yllcenter");
  EXPECT_HAS(err("ncols 3.5\nnrows 2\n"), "ncols");
  EXPECT_HAS(err("ncols 3\nnrows 2 4\n"), "line 2");
}

TEST(XyzPoints, ParsesScannerFilesAndRejectsBadLines) {
  using tools::site::ParseXyzPoints;
  const auto pts = ParseXyzPoints("# header\n1 2 3\n\n4,5,6,255,0,0\r\n// comment\n-1e-3\t2 3.5 0.7\n", "c.xyz");
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_DOUBLE_EQ(pts[1].y, 5);
  EXPECT_DOUBLE_EQ(pts[2].x, -1e-3);
  auto err = [](const std::string& text) {
    try {
      (void)ParseXyzPoints(text, "c.xyz");
    } catch (const tools::ToolError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_HAS(err("1 2 3\n1 2\n"), "c.xyz: line 2: expected at least 3 numbers");
  EXPECT_HAS(err("1 2 3\n1 2 nan\n"), "line 2: expected a number for z, found \"nan\"");
  EXPECT_HAS(err("1 2 3\n1 2 3x\n"), "line 2");
  EXPECT_HAS(err("# nothing\n"), "no points");
}

TEST(SiteLoad, DataFileErrorsNameTheirFileAndLine) {
  TempDir dir;
  dir.Write("pts.xyz", "0 0 0\n1 1\n");
  EXPECT_HAS(Error(With(R"("obstacles": [{"type": "point_cloud", "file": "pts.xyz"}])"), dir), "pts.xyz: line 2");
  dir.Write("t.asc", "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n0 0\n0 0\n");
  EXPECT_HAS(Error(With(R"("obstacles": [{"type": "heightfield", "file": "t.asc", "bottom_z": 1}])"), dir),
             "obstacles[0].bottom_z: must be below");
}

TEST(SiteLoad, SiteIdFollowsContentAndReferencedFiles) {
  TempDir dir;
  dir.Write("pts.xyz", "0 0 0\n");
  const std::string json = With(R"("obstacles": [{"type": "point_cloud", "file": "pts.xyz"}])");
  const auto a = ParseSite(json, dir.dir() + "/s.json", dir.dir()).site_id;
  dir.Write("pts.xyz", "0 0 0.5\n");
  const auto b = ParseSite(json, dir.dir() + "/s.json", dir.dir()).site_id;
  EXPECT_NE(a, b);
  // Formatting does not matter, content does.
  const auto c =
      ParseSite(With(R"("obstacles":[{"file":"pts.xyz","type":"point_cloud"}])"), dir.dir() + "/s.json", dir.dir())
          .site_id;
  EXPECT_EQ(b, c);
}

TEST(ReferenceSites, LoadAndKeepTheMachineClear) {
  for (const char* name : {"paper-corner", "paper-trench", "paper-wave"}) {
    SCOPED_TRACE(name);
    const auto site = LoadSite(std::string(STICKSLIP_SOURCE_DIR) + "/tools/reference/sites/" + name + ".json");
    EXPECT_EQ(site.name, name);
    const auto g = tools::site::GridGeometry(site.grid);
    EXPECT_EQ(g.voxel_um, 150000);
    EXPECT_NEAR(static_cast<double>(g.nx) * g.ny * g.nz, 1.6e6, 0.1e6);  // the paper's 1.6e6 voxels
    // The machine at the centre; the map spans the dig depth and the boom.
    EXPECT_NEAR(site.machine_position_m.x, site.grid.origin_m.x + site.grid.extent_m.x / 2, 1e-9);
    EXPECT_LE(site.grid.origin_m.z, -4.9);
    EXPECT_GE(site.grid.origin_m.z + site.grid.extent_m.z, 9);
    int stencils = 0;
    for (const auto& o : site.obstacles) stencils += o->IsStencil() ? 1 : 0;
    EXPECT_EQ(stencils, 1);
    // Tracks and house (within 3 m of the swing axis, up to 3.5 m high)
    // stay at least 1.5 m from every obstacle.
    for (double x = -3; x <= 3; x += 0.25)
      for (double y = -3; y <= 3; y += 0.25)
        for (double z = 0; z <= 3.5; z += 0.25) {
          if (x * x + y * y > 9) continue;
          ASSERT_GE(site.Distance({x, y, z}), 1.5) << x << " " << y << " " << z;
        }
    // The dig volume is in front of the machine, within the bucket's reach
    // (9.9 m) and dig depth (6.7 m).
    const auto dig = site.DigBounds();
    EXPECT_GE(dig.min.x, 4);
    EXPECT_LE(dig.max.x, 9.9);
    EXPECT_GE(dig.min.z, -6.7);
    EXPECT_TRUE(site.InDigVolume({6.5, 0, -1}));
  }
}

}  // namespace
