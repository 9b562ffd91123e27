// Repair counts what it does, and the maps of imperfect meshes never
// promise more clearance than the exact distance (CGAL) to the geometry the
// file meant: a closed solid, a solid with a hole, a solid with faces the
// wrong way round, a defective STL, and a sheet.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "cgal_reference.hpp"
#include "mesh_files.hpp"
#include "site_test_support.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/site/mesh_repair.hpp"
#include "tools/site/site.hpp"

namespace {

using namespace site_test;
using tools::site::RepairMesh;

std::vector<Triangle> Joined(const tools::site::RepairedMesh& r) {
  std::vector<Triangle> all = r.surface;
  all.insert(all.end(), r.caps.begin(), r.caps.end());
  return all;
}

// A box soup with the defects exporters leave: a corner a few µm off its
// neighbours', a zero-area sliver along an edge, a repeated triangle and
// faces the wrong way round.
std::vector<Triangle> DefectiveBox(const Vec3& lo, const Vec3& hi) {
  std::vector<Triangle> t = BoxTriangles(lo, hi, {});
  t[3].b = t[3].b + Vec3{3e-6, -2e-6, 1e-6};
  t.push_back({lo, (lo + Vec3{hi.x, lo.y, lo.z}) * 0.5, Vec3{hi.x, lo.y, lo.z}});
  t.push_back(t[7]);
  for (int i : {2, 5, 9}) std::swap(t[static_cast<std::size_t>(i)].b, t[static_cast<std::size_t>(i)].c);
  return t;
}

TEST(MeshRepair, CountsWhatItDoesAndClosesTheSurface) {
  const auto r = RepairMesh(AsMesh(DefectiveBox({0, 0, 0}, {1, 2, 3})), 1e-5);
  EXPECT_EQ(r.report.input_triangles, 14u);
  EXPECT_EQ(r.report.welded_vertices, 1u);
  EXPECT_NEAR(r.report.weld_shift_m, std::sqrt(14e-12), 1e-9);
  EXPECT_EQ(r.report.degenerate, 1u);
  EXPECT_EQ(r.report.duplicates, 1u);
  EXPECT_EQ(r.report.flipped, 3u);
  EXPECT_EQ(r.report.holes, 0u);
  EXPECT_EQ(r.surface.size(), 12u);
  EXPECT_NO_THROW(tools::mesh::RequireClosed(AsMesh(Joined(r)), "repaired"));
  EXPECT_NEAR(tools::mesh::SignedVolume(AsMesh(Joined(r))), 6.0, 1e-4);
  EXPECT_NE(r.report.Summary().find("1 vertices welded"), std::string::npos) << r.report.Summary();
  // Without a weld tolerance the stray corner stays: two holes' worth of
  // open edges are capped instead.
  const auto exact = RepairMesh(AsMesh(DefectiveBox({0, 0, 0}, {1, 2, 3})), 0);
  EXPECT_EQ(exact.report.welded_vertices, 0u);
  EXPECT_GT(exact.report.holes, 0u);
  EXPECT_NO_THROW(tools::mesh::RequireClosed(AsMesh(Joined(exact)), "capped"));
}

TEST(MeshRepair, AHoleIsCappedFlat) {
  auto t = BoxTriangles({0, 0, 0}, {1, 1, 1}, {});
  t.erase(t.begin() + 2, t.begin() + 4);  // the top face (z = 1)
  const auto r = RepairMesh(AsMesh(t), 1e-5);
  EXPECT_EQ(r.report.holes, 1u);
  EXPECT_EQ(r.report.hole_edges, 4u);
  EXPECT_NEAR(r.report.hole_max_off_plane_m, 0, 1e-12);
  EXPECT_NO_THROW(tools::mesh::RequireClosed(AsMesh(Joined(r)), "capped"));
  EXPECT_NEAR(tools::mesh::SignedVolume(AsMesh(Joined(r))), 1.0, 1e-12);
  // An open sheet's cap runs back over it: no volume, the sheet stays.
  const auto sheet = RepairMesh(AsMesh({t[0], t[1]}), 1e-5);
  EXPECT_EQ(sheet.report.holes, 1u);
  EXPECT_NEAR(tools::mesh::SignedVolume(AsMesh(Joined(sheet))), 0, 1e-12);
}

struct Case {
  std::string file;        // written into the site's directory
  std::string bytes;       // its content
  std::string extra_keys;  // e.g. "\"solid\": false, \"thickness\": 0.2"
  CgalReference reference;
  // Optional: points no voxel with a clearance may hold.
  std::function<bool(const Vec3&)> solid = nullptr;
};

// Builds a map (0.2 m voxels) of a 5 x 5 x 3.5 m site holding the case's mesh and checks
// every voxel: never more than the exact distance, and at most one code
// step (plus the weld's µm) less, so the map is neither wrong nor vacuous.
void CheckMap(const Case& c) {
  SCOPED_TRACE(c.file);
  TempDir dir;
  dir.Write(c.file, c.bytes);
  const std::string json = R"({"format": "stickslip-site/1", "grid": {"origin": [-0.5, -0.5, -0.5],
    "extent": [5, 5, 3.5], "voxel": 0.2}, "machine": {"position": [0, 0, 0]},
    "obstacles": [{"type": "mesh", "name": "m", "file": ")" +
                           c.file + "\"" + (c.extra_keys.empty() ? "" : ", " + c.extra_keys) + "}]}";
  const auto site = tools::site::ParseSite(json, dir.dir() + "/s.json", dir.dir());
  tools::site::MapOptions options;
  options.threads = 2;
  const auto map = tools::site::GenerateSiteMap(site, options);
  const auto& g = map.geometry;
  const double delta = g.code_step_um * 1e-6;
  std::size_t zero = 0, clear = 0, over = 0, loose = 0;
  for (std::int64_t k = 0; k < g.nz; ++k) {
    for (std::int64_t j = 0; j < g.ny; ++j) {
      for (std::int64_t i = 0; i < g.nx; ++i) {
        const std::uint8_t code = map.codes[static_cast<std::size_t>((k * g.ny + j) * g.nx + i)];
        const double exact = c.reference.Distance(tools::site::VoxelCentre(g, i, j, k));
        const double stored = code * delta;
        if (stored > exact + 1e-9) ++over;
        if (code > 0 && c.solid && c.solid(tools::site::VoxelCentre(g, i, j, k))) ++over;
        if (std::min(exact, 255 * delta) - stored > delta + 2e-5) ++loose;
        (code == 0 ? zero : clear) += 1;
      }
    }
  }
  EXPECT_EQ(over, 0u) << "voxels whose clearance exceeds the exact distance";
  EXPECT_EQ(loose, 0u) << "voxels more than a code step below the exact distance";
  EXPECT_GT(zero, 10u);
  EXPECT_GT(clear, 5000u);
}

const std::vector<Triangle>& L() {
  static const auto l = LPrism({1, 1, 0.25}, 2.5, 1.5);
  return l;
}
const std::vector<Triangle>& Box() {
  static const auto box = BoxTriangles({1, 1.5, 0}, {3, 2.5, 1.75}, {});
  return box;
}
// A tilted plate.
const std::vector<Triangle> kPlate = {{{0.5, 0.5, 0.5}, {3.5, 0.5, 1.5}, {3.5, 3.5, 1.5}},
                                      {{0.5, 0.5, 0.5}, {3.5, 3.5, 1.5}, {0.5, 3.5, 0.5}}};

TEST(MeshMap, ClosedObj) { CheckMap({"closed.obj", mesh_files::Obj(L()), "", CgalReference(L(), true)}); }

TEST(MeshMap, BoxWithAHoleIsTheBoxItWasMeantToBe) {
  auto holed = Box();
  holed.erase(holed.begin() + 2, holed.begin() + 4);  // no top
  // And Jacobson's solid of the open mesh as it is, |w0| >= 0.5, is solid
  // in the map too.
  auto jacobson = [holed](const Vec3& p) { return std::fabs(tools::mesh::WindingNumber(holed, p)) >= 0.5; };
  CheckMap({"holed.ply", mesh_files::PlyAscii(holed), "", CgalReference(Box(), true), jacobson});
}

TEST(MeshMap, FacesTheWrongWayRoundAreTurned) {
  auto unoriented = L();
  for (std::size_t i = 0; i < unoriented.size(); i += 3) std::swap(unoriented[i].b, unoriented[i].c);
  CheckMap({"unoriented.ply", mesh_files::PlyBinary(unoriented), "", CgalReference(L(), true)});
}

TEST(MeshMap, DefectiveStl) {
  const auto stl = tools::mesh::BinaryStl(AsMesh(DefectiveBox({1, 1.5, 0}, {3, 2.5, 1.75})));
  CheckMap({"defective.stl", std::string(stl.begin(), stl.end()), "", CgalReference(Box(), true)});
}

TEST(MeshMap, PosedGlb) {
  const auto moved = BoxTriangles({1.5, 2, 0.5}, {3.5, 3, 2.25}, {});
  CheckMap({"moved.glb", mesh_files::Glb(Box()), R"("position": [0.5, 0.5, 0.5])", CgalReference(moved, true)});
}

TEST(MeshMap, SheetWithThickness) {
  CheckMap({"plate.gltf", mesh_files::Gltf(kPlate), R"("solid": false, "thickness": 0.2)",
            CgalReference(kPlate, false, 0.1)});
}

// The same plate as a solid: its cap runs back over it, so there is no
// volume and the plate itself is the obstacle.
TEST(MeshMap, OpenSheetAsSolidKeepsTheSheet) {
  CheckMap({"plate.obj", mesh_files::Obj(kPlate), "", CgalReference(kPlate, false, 0)});
}

}  // namespace
