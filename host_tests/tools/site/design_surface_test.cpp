// The LandXML design surface stencil: read in northing-easting-elevation
// order from survey coordinates, its solid below the TIN (checked against a
// brute-force union of prisms), its dig volume above it, and bad files named
// by line.
#include <gtest/gtest.h>

#include <cstdio>

#include "survey_test_support.hpp"
#include "tools/site/landxml_files.hpp"
#include "tools/site/site.hpp"

namespace {

using namespace site_test;
using tools::site::ParseSite;

struct RefTin {
  std::vector<Vec3> v;
  std::vector<std::array<std::size_t, 3>> faces;  // visible ones
  double bottom = 0;
  // Each face's prism, closed, by brute force.
  static bool InPlan(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p, double& z) {
    const double d = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    const double l1 = ((b.x - p.x) * (c.y - p.y) - (b.y - p.y) * (c.x - p.x)) / d;
    const double l2 = ((c.x - p.x) * (a.y - p.y) - (c.y - p.y) * (a.x - p.x)) / d;
    const double l3 = 1 - l1 - l2;
    z = l1 * a.z + l2 * b.z + l3 * c.z;
    return l1 >= 0 && l2 >= 0 && l3 >= 0;
  }
  double Distance(const Vec3& p) const {
    double best = 1e300;
    for (const auto& f : faces) {
      const Vec3 a = v[f[0]], b = v[f[1]], c = v[f[2]];
      double z = 0;
      if (InPlan(a, b, c, p, z) && p.z <= z && p.z >= bottom) return 0;
      auto lo = [this](Vec3 q) { return Vec3{q.x, q.y, bottom}; };
      const Triangle prism[8] = {{a, b, c},     {lo(a), lo(b), lo(c)}, {a, b, lo(b)}, {a, lo(b), lo(a)},
                                 {b, c, lo(c)}, {b, lo(c), lo(b)},     {c, a, lo(a)}, {c, lo(a), lo(c)}};
      for (const auto& t : prism) best = std::min(best, tools::mesh::PointTriangleDistance(p, t));
    }
    return best;
  }
};

// A 7 x 6 grid design (a trench with a sloping floor), faces in random
// orientation, one face hidden; written in survey coordinates.
std::string TinXml(RefTin& ref, const std::string& crs = "32633", const char* unit = "meter") {
  std::mt19937 rng(7);
  std::string pts;
  const int nx = 7, ny = 6;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = -2.6 + 0.83 * i, y = -2.1 + 0.81 * j;
      const double z = -1.0 + 0.25 * y * y + 0.08 * x;
      char line[160];
      std::snprintf(line, sizeof line, "<P id=\"p%d\">%.4f %.4f %.4f</P>\n", j * nx + i, y + kN0, x + kE0, z + kZ0);
      pts += line;
      double n = 0, e = 0, el = 0;
      std::sscanf(line + std::string(line).find('>') + 1, "%lf %lf %lf", &n, &e, &el);
      ref.v.push_back({e - kE0, n - kN0, el - kZ0});
    }
  std::string faces;
  int count = 0;
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i, b = a + 1, c = a + nx + 1, d = a + nx;
      for (const auto& f : {std::array<int, 3>{a, b, c}, std::array<int, 3>{a, c, d}}) {
        const bool flip = rng() % 2 == 0, hidden = count++ == 17;
        char line[96];
        std::snprintf(line, sizeof line, "<F%s>p%d p%d p%d</F>\n", hidden ? " i=\"1\"" : "", f[0], flip ? f[2] : f[1],
                      flip ? f[1] : f[2]);
        faces += line;
        if (!hidden) {
          ref.faces.push_back(
              {static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]), static_cast<std::size_t>(f[2])});
        }
      }
    }
  double lowest = 1e300;
  for (const auto& p : ref.v) lowest = std::min(lowest, p.z);
  ref.bottom = lowest - 0.4;
  return std::string("<?xml version=\"1.0\"?>\n<LandXML xmlns=\"http://www.landxml.org/schema/LandXML-1.2\">\n") +
         "<Units><Metric linearUnit=\"" + unit + "\"/></Units>\n" +
         (crs.empty() ? "" : "<CoordinateSystem epsgCode=\"" + crs + "\"/>\n") +
         "<Surfaces>\n<Surface name=\"design\">\n<Definition surfType=\"TIN\">\n<Pnts>\n" + pts + "</Pnts>\n<Faces>\n" +
         faces + "</Faces>\n</Definition>\n</Surface>\n</Surfaces>\n</LandXML>\n";
}

TEST(DesignSurface, MapIsConservativeAndTheDigVolumeLiesAboveTheDesign) {
  const TempDir dir;
  RefTin ref;
  dir.Write("design.xml", TinXml(ref));
  const auto site =
      ParseSite(SurveySite(R"({"type": "design_surface", "name": "trench", "file": "design.xml", "thickness": 0.4})",
                           R"("soil": {"surface_z": 0.5}, )"),
                dir.dir() + "/s.json", dir.dir());
  ASSERT_EQ(site.obstacles.size(), 1u);
  const auto& o = *site.obstacles[0];
  EXPECT_TRUE(o.IsStencil());
  EXPECT_HAS(o.Describe(), "59 faces");
  EXPECT_HAS(site.data_notes.back(), "1 invisible face(s) (holes) left out");
  tools::site::MapOptions opt;
  opt.slack_samples = 0;
  const auto map = tools::site::GenerateSiteMap(site, opt);
  const auto v = MapViolations(map, [&](const Vec3& p) { return ref.Distance(p); });
  EXPECT_EQ(v.count, 0u) << v.worst << " at " << v.where.x << " " << v.where.y << " " << v.where.z;
  EXPECT_GT(v.zero_codes, 0u);
  // Random points: the obstacle's own distance is the exact one.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-3, 3), uz(-2.5, 1);
  for (int i = 0; i < 400; ++i) {
    const Vec3 p{ux(rng), ux(rng), uz(rng)};
    ASSERT_NEAR(o.Distance(p), ref.Distance(p), 1e-9) << p.x << " " << p.y << " " << p.z;
  }
  // Over the design and under the soil: to dig. Under the design: solid.
  double z = 0;
  const Vec3 a = ref.v[8], b = ref.v[9], c = ref.v[16];
  const Vec3 mid = (a + b + c) * (1.0 / 3);
  ASSERT_TRUE(RefTin::InPlan(a, b, c, mid, z));
  EXPECT_TRUE(site.InDigVolume({mid.x, mid.y, z + 0.01}));
  EXPECT_FALSE(site.InDigVolume({mid.x, mid.y, 0.51}));
  EXPECT_FALSE(site.InDigVolume({mid.x, mid.y, z - 0.01}));
  EXPECT_TRUE(site.InsideStencilSolid({mid.x, mid.y, z - 0.01}));
  EXPECT_FALSE(site.InDigVolume({3.5, 0, 0}));  // beyond the footprint
  const auto dig = site.DigBounds();
  EXPECT_LE(dig.min.z, z);
  EXPECT_GE(dig.max.z, 0.5);
}

TEST(DesignSurface, FeetAreConvertedAndTheSurfaceIsPickedByName) {
  RefTin ref;
  std::string xml = TinXml(ref, "", "USSurveyFoot");
  const double ft = 1200.0 / 3937.0;
  const Vec3 origin{(ref.v[0].x + kE0) * ft, (ref.v[0].y + kN0) * ft, (ref.v[0].z + kZ0) * ft};
  const auto s = tools::site::ParseLandXmlSurface(xml, "ft.xml", "design", origin);
  EXPECT_NEAR(s.tin.vertices[0].x, 0, 1e-6);
  EXPECT_NEAR(s.tin.vertices[8].x, (ref.v[8].x - ref.v[0].x) * ft, 1e-6);
  EXPECT_NEAR(s.tin.vertices[8].y, (ref.v[8].y - ref.v[0].y) * ft, 1e-6);
  EXPECT_NEAR(s.tin.vertices[8].z, (ref.v[8].z - ref.v[0].z) * ft, 1e-6);
  EXPECT_HAS(ErrorOf([&] { (void)tools::site::ParseLandXmlSurface(xml, "ft.xml", "other", origin); }),
             "ft.xml: no surface named \"other\"; it holds \"design\"");
}

TEST(DesignSurface, BadFilesNameTheLine) {
  RefTin ref;
  const std::string good = TinXml(ref);
  auto err = [](const std::string& xml) {
    return ErrorOf([&] { (void)tools::site::ParseLandXmlSurface(xml, "d.xml", "", {kE0, kN0, kZ0}); });
  };
  auto replace = [&](std::string from, std::string to) {
    std::string s = good;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  EXPECT_HAS(err(good.substr(0, good.size() / 2)), "d.xml: line ");
  EXPECT_HAS(err(good.substr(0, good.size() / 2)), "not well-formed XML");
  EXPECT_HAS(err(replace("<P id=\"p3\">", "<P id=\"p3\">nan ")), "d.xml: line 12: point \"p3\": expected three finite");
  EXPECT_HAS(err(replace(">p0 p1 p8<", ">p0 p1 p999<")), "no point with id \"p999\"");
  EXPECT_HAS(err(replace("surfType=\"TIN\"", "surfType=\"grid\"")), "d.xml: line 7: surfType \"grid\"");
  EXPECT_HAS(err(replace("<P id=\"p3\">", "<P id=\"p2\">")), "d.xml: line 12: point id \"p2\" is used twice");
  EXPECT_HAS(err(replace(std::to_string(kN0).substr(0, 7), "9401234")), "in the local frame; expected within");
  EXPECT_HAS(err("<LandXML/>"), "d.xml: no <Surfaces><Surface>");
  EXPECT_HAS(err("<Other/>"), "d.xml: line 1: expected a <LandXML> root");
  EXPECT_HAS(ErrorOf([&] {
               (void)tools::site::ParseLandXmlSurface(good, "d.xml", "", {kE0, kN0, kZ0}, 1000);
             }),
             "too many points for what is left of the memory budget");
  // The CRS: compared with the site's.
  const TempDir dir;
  RefTin ref2;
  dir.Write("zone32.xml", TinXml(ref2, "32632"));
  EXPECT_HAS(ErrorOf([&] {
               (void)ParseSite(SurveySite(R"({"type": "design_surface", "file": "zone32.xml"})"), dir.dir() + "/s.json",
                               dir.dir());
             }),
             "zone32.xml: CoordinateSystem: its coordinate reference system is WGS 84 / UTM zone 32N");
}

}  // namespace

namespace {

// The committed reference survey site (stickslip-survey-site-gen --reference):
// every survey format at once, the paper's trench as a design surface.
TEST(ReferenceSurveySite, LoadsWithItsDesignTrenchInFrontOfTheMachine) {
  const auto site =
      tools::site::LoadSite(std::string(STICKSLIP_SOURCE_DIR) + "/tools/reference/sites/survey/site.json");
  EXPECT_EQ(site.name, "survey-trench");
  ASSERT_EQ(site.obstacles.size(), 4u);
  ASSERT_EQ(site.utilities.size(), 1u) << "the pipes' CSV: utilities, not in the map";
  EXPECT_EQ(tools::site::UtilityCapsulesUm(site).size(), 3u) << "two runs, three segments";
  int stencils = 0;
  for (const auto& o : site.obstacles) stencils += o->IsStencil() ? 1 : 0;
  EXPECT_EQ(stencils, 1);
  std::string notes;
  for (const auto& n : site.data_notes) notes += n + "\n";
  EXPECT_HAS(notes, "dem.tif: 1 NODATA sample(s)");
  EXPECT_HAS(notes, "design.xml: CRS WGS 84 / UTM zone 33N (EPSG:32633)");
  EXPECT_HAS(notes, "scan.las: CRS");
  // The trench floor 1.5 m below the ground, 4.5 to 9 m ahead.
  EXPECT_TRUE(site.InDigVolume({6.75, 0, -1.0}));
  EXPECT_TRUE(site.InsideStencilSolid({6.75, 0, -1.6}));
  EXPECT_FALSE(site.InDigVolume({3.5, 0, -1.0}));
  EXPECT_GT(site.Distance({0, 0, 1.5}), 0.5);  // the machine's place is clear
}

}  // namespace
