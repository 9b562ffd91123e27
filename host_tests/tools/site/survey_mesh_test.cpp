// Meshes in survey coordinates: an STL is shifted into the local frame in
// double precision; a mesh read through assimp's 32-bit floats is grown by
// their rounding, and refused where that rounding is decimetres; a mesh
// without "frame" stays local.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "mesh_files.hpp"
#include "survey_test_support.hpp"
#include "tools/common/mesh_stl_io.hpp"
#include "tools/site/mesh_import.hpp"
#include "tools/site/site.hpp"

namespace {

using namespace site_test;
using tools::site::LoadMeshFile;
using tools::site::MeshImportOptions;
using tools::site::ParseSite;
using tools::site::Site;

// A box whose min corner lies `at` from the survey origin, in survey
// coordinates written with every digit.
std::vector<Triangle> SurveyBox(const Vec3& at, const Vec3& size) {
  const Vec3 lo{kE0 + at.x, kN0 + at.y, kZ0 + at.z};
  return BoxTriangles(lo, lo + size, {});
}

std::string PreciseAsciiStl(const std::vector<Triangle>& tris) {
  std::ostringstream s;
  s.precision(17);
  s << "solid survey\n";
  for (const auto& t : tris) {
    s << "facet normal 0 0 0\nouter loop\n";
    for (const Vec3& v : {t.a, t.b, t.c}) s << "vertex " << v.x << " " << v.y << " " << v.z << "\n";
    s << "endloop\nendfacet\n";
  }
  s << "endsolid survey\n";
  return s.str();
}

TEST(SurveyMesh, AsciiStlInSurveyCoordinatesLandsExactlyInTheLocalFrame) {
  const TempDir dir;
  dir.Write("tank.stl", PreciseAsciiStl(SurveyBox({1.25, -0.5, 0.125}, {1.5, 1.0, 0.75})));
  const Site s = ParseSite(SurveySite(R"({"type": "mesh", "name": "tank", "file": "tank.stl", "frame": "survey"})"),
                           dir.dir() + "/s.json", dir.dir());
  ASSERT_EQ(s.obstacles.size(), 1u);
  const auto b = s.obstacles[0]->Bounds();
  // The bounds carry the obstacle's growth (weld and rounding: well below a
  // micrometre for a double-precision reader).
  EXPECT_NEAR(b.min.x, 1.25, 1e-4);
  EXPECT_NEAR(b.min.y, -0.5, 1e-4);
  EXPECT_NEAR(b.min.z, 0.125, 1e-4);
  EXPECT_NEAR(b.max.x, 2.75, 1e-4);
  EXPECT_TRUE(s.obstacles[0]->Inside({2.0, 0.0, 0.5}));
  EXPECT_FALSE(s.obstacles[0]->Inside({2.0, 0.0, 0.9}));
}

TEST(SurveyMesh, AMeshWithoutFrameStaysLocalEvenWithASiteFrame) {
  const TempDir dir;
  tools::mesh::Mesh m;
  m.triangles = BoxTriangles({0.5, 0.5, 0}, {1.5, 1.5, 1}, {});
  dir.Write("hut.stl", tools::mesh::AsciiStl(m));
  const Site s = ParseSite(SurveySite(R"({"type": "mesh", "file": "hut.stl"})"), dir.dir() + "/s.json", dir.dir());
  EXPECT_NEAR(s.obstacles[0]->Bounds().min.x, 0.5, 1e-4);
}

TEST(SurveyMesh, SurveyFrameNeedsASiteFrameAndTheLocalRange) {
  const TempDir dir;
  dir.Write("tank.stl", PreciseAsciiStl(SurveyBox({0, 0, 0}, {1, 1, 1})));
  const std::string no_frame = R"({"format": "stickslip-site/1", "grid": {"origin": [-3, -3, -2], "extent": [5, 5, 4],
      "voxel": 0.25, "code_step": 0.02}, "machine": {"position": [0, 0, 0]},
      "obstacles": [{"type": "mesh", "file": "tank.stl", "frame": "survey"}]})";
  EXPECT_HAS(ErrorOf([&] { (void)ParseSite(no_frame, dir.dir() + "/s.json", dir.dir()); }), "needs a site_frame");
  // Survey coordinates left local: far out of the local range, and said so.
  EXPECT_HAS(ErrorOf([&] {
               (void)ParseSite(SurveySite(R"({"type": "mesh", "file": "tank.stl", "frame": "local"})"),
                               dir.dir() + "/s.json", dir.dir());
             }),
             "out of range");
  // 20 km from the survey origin: in range as a file, not once shifted.
  dir.Write("far.stl", PreciseAsciiStl(SurveyBox({20000, 0, 0}, {1, 1, 1})));
  EXPECT_HAS(ErrorOf([&] {
               (void)ParseSite(SurveySite(R"({"type": "mesh", "file": "far.stl", "frame": "survey"})"),
                               dir.dir() + "/s.json", dir.dir());
             }),
             "once shifted into the local frame");
}

TEST(SurveyMesh, AssimpFloatsInSurveyCoordinatesAreRefusedWithTheWayOut) {
  const TempDir dir;
  dir.Write("tank.obj", mesh_files::Obj(SurveyBox({1, 1, 0}, {1, 1, 1})));
  const std::string e = ErrorOf([&] {
    (void)ParseSite(SurveySite(R"({"type": "mesh", "file": "tank.obj", "frame": "survey"})"), dir.dir() + "/s.json",
                    dir.dir());
  });
  EXPECT_HAS(e, "tank.obj");
  EXPECT_HAS(e, "32-bit floats");
  EXPECT_HAS(e, "local coordinates");
}

// The bound the reader reports holds for every vertex: checked against the
// decimal coordinates written into the file, not against the reader.
TEST(SurveyMesh, TheReportedRoundingBoundsEveryVertexAssimpReads) {
  const TempDir dir;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-6000.0, 6000.0);
  std::vector<Triangle> tris;
  for (int i = 0; i < 200; ++i) {
    const Vec3 a{coord(rng), coord(rng), coord(rng)};
    tris.push_back({a, a + Vec3{1.3, 0, 0}, a + Vec3{0, 0.7, 0.2}});
  }
  const std::string path = dir.Write("local.obj", mesh_files::Obj(tris));
  const tools::mesh::Mesh m = LoadMeshFile(path, MeshImportOptions{});
  ASSERT_EQ(m.triangles.size(), tris.size());
  EXPECT_GT(m.coordinate_error_m, 0.0);
  EXPECT_LT(m.coordinate_error_m, 0.002);  // 6 km in floats: about half a millimetre
  double worst = 0;
  for (std::size_t i = 0; i < tris.size(); ++i) {
    const Triangle& w = tris[i];
    const Triangle& r = m.triangles[i];
    for (auto [p, q] : {std::pair{w.a, r.a}, std::pair{w.b, r.b}, std::pair{w.c, r.c}}) {
      worst = std::max(worst, std::sqrt(Dot(p - q, p - q)));
    }
  }
  EXPECT_GT(worst, 0.0);  // the floats really did round
  EXPECT_LE(worst, m.coordinate_error_m);
}

}  // namespace
