// Buried pipes: capsules along polylines from the site JSON or CSV, in
// survey coordinates; the map below the closed-form capsule distance; bad
// rows named by line.
#include <gtest/gtest.h>

#include "survey_test_support.hpp"
#include "tools/site/landxml_files.hpp"
#include "tools/site/pipe_files.hpp"
#include "tools/site/site.hpp"

namespace {

using namespace site_test;
using tools::site::ParseSite;

TEST(Pipe, MapIsConservativeForPipesFromJsonAndCsv) {
  const TempDir dir;
  // A run from the CSV (survey coordinates, per-row radius) and one in the JSON.
  dir.Write("pipes.csv",
            "run,easting,northing,elevation,radius\n"
            "water,500121.25,5401233.75,311.5,0.15\n"
            "water,500123.75,5401235.25,311.25,0.15\n"
            "water,500124.75,5401236.25,312.0,0.15\n");
  const auto site = ParseSite(SurveySite(R"({"type": "pipe", "name": "water", "file": "pipes.csv"},
    {"type": "pipe", "name": "gas", "radius": 0.08, "frame": "local", "points": [[-2, 1.5, -0.6], [2, -1.5, -0.4]]})"),
                              dir.dir() + "/s.json", dir.dir());
  ASSERT_EQ(site.obstacles.size(), 2u);
  const std::vector<std::array<Vec3, 2>> water = {{Vec3{-2, -1, -1}, Vec3{0.5, 0.5, -1.25}},
                                                  {Vec3{0.5, 0.5, -1.25}, Vec3{1.5, 1.5, -0.5}}};
  auto exact = [&](const Vec3& p) {
    double best = CapsuleDistance(p, {-2, 1.5, -0.6}, {2, -1.5, -0.4}, 0.08);
    for (const auto& s : water) best = std::min(best, CapsuleDistance(p, s[0], s[1], 0.15));
    return best;
  };
  tools::site::MapOptions opt;
  opt.slack_samples = 0;
  const auto map = tools::site::GenerateSiteMap(site, opt);
  const auto v = MapViolations(map, exact);
  EXPECT_EQ(v.count, 0u) << v.worst;
  EXPECT_GT(v.zero_codes, 0u);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p{u(rng), u(rng), u(rng) / 2 - 0.8};
    ASSERT_NEAR(site.Distance(p), exact(p), 1e-9);
    ASSERT_EQ(site.InsideAnyObstacle(p), exact(p) == 0);
  }
}

// A LandXML gravity network: two pipes between three manholes, inverts per
// pipe (and a sump where none is given), diameters in millimetres.
std::string Network(const std::string& pipe2_end = "MH3") {
  return std::string("<?xml version=\"1.0\"?>\n<LandXML>\n<Units><Metric linearUnit=\"millimeter\"/></Units>\n") +
         "<CoordinateSystem epsgCode=\"32633\"/>\n<PipeNetworks><PipeNetwork name=\"sewer\">\n<Structs>\n" +
         "<Struct name=\"MH1\" elevSump=\"310000\"><Center>5401234750 500122250</Center>" +
         "<Invert refPipe=\"P1\" elev=\"310500\"/></Struct>\n" +
         "<Struct name=\"MH2\" elevSump=\"310200\"><Center>5401235750 500123250</Center></Struct>\n" +
         "<Struct name=\"MH3\" elevSump=\"310100\"><Center>5401235750 500125250</Center></Struct>\n" +
         "</Structs>\n<Pipes>\n<Pipe name=\"P1\" refStart=\"MH1\" refEnd=\"MH2\"><CircPipe "
         "diameter=\"400\"/></Pipe>\n" +
         "<Pipe name=\"P2\" refStart=\"MH2\" refEnd=\"" + pipe2_end +
         "\"><CircPipe diameter=\"300\"/></Pipe>\n</Pipes>\n</PipeNetwork></PipeNetworks>\n</LandXML>\n";
}

TEST(Pipe, LandXmlNetworksRunBetweenTheirStructuresInverts) {
  const TempDir dir;
  dir.Write("sewer.xml", Network());
  const auto site = ParseSite(SurveySite(R"({"type": "pipe", "name": "sewer", "file": "sewer.xml"})"),
                              dir.dir() + "/s.json", dir.dir());
  // P1: MH1 (-1, 0) invert 310.5 -> MH2 (0, 1) sump 310.2, radius 0.2; P2:
  // MH2 -> MH3 (2, 1) at the sumps 310.2 and 310.1, radius 0.15.
  const Vec3 mh1{-1, 0, 310.5 - kZ0 + 0.2}, mh2a{0, 1, 310.2 - kZ0 + 0.2}, mh2b{0, 1, 310.2 - kZ0 + 0.15},
      mh3{2, 1, 310.1 - kZ0 + 0.15};
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < 500; ++i) {
    const Vec3 p{u(rng), u(rng), u(rng) / 2 - 2};
    const double exact = std::min(CapsuleDistance(p, mh1, mh2a, 0.2), CapsuleDistance(p, mh2b, mh3, 0.15));
    ASSERT_NEAR(site.Distance(p), exact, 1e-9);
  }
  auto err = [&](const std::string& xml) {
    return ErrorOf([&] { (void)tools::site::ParseLandXmlPipes(xml, "n.xml", {kE0, kN0, kZ0}); });
  };
  EXPECT_HAS(err(Network("MH9")), "n.xml: line 13: pipe \"P2\": refEnd names no structure");
  std::string no_diameter = Network();
  no_diameter.replace(no_diameter.find("diameter=\"300\""), 14, "size=\"300\"");
  EXPECT_HAS(err(no_diameter), "n.xml: line 13: pipe \"P2\": expected <CircPipe diameter>");
  std::string no_elev = Network();
  no_elev.replace(no_elev.find(" elevSump=\"310100\""), 18, "");
  EXPECT_HAS(err(no_elev), "pipe \"P2\": its structure gives no <Invert> for it and no elevSump");
  EXPECT_HAS(err("<LandXML/>"), "n.xml: no <PipeNetworks>");
}

TEST(Pipe, BadRowsAndKeysNameTheirPlace) {
  auto csv = [](const std::string& text, double radius = 0.1) {
    return ErrorOf([&] { (void)tools::site::ParsePipeCsv(text, "p.csv", radius); });
  };
  EXPECT_HAS(csv("a,0,0,0\na,1,x,0\n"), "p.csv: line 2: expected \"run, x, y, z[, radius]\"");
  EXPECT_HAS(csv("a,0,0,0\nb,1,1,0\n"), "p.csv: line 2: run \"a\" has a single vertex");
  EXPECT_HAS(csv("a,0,0,0\na,1,0,0\nb,0,0,0\nb,1,1,1\na,2,2,2\n"), "p.csv: line 5: the rows of run \"a\"");
  EXPECT_HAS(csv("a,0,0,0\na,1,0,0\n", 0), "p.csv: line 1: radius 0 m");
  EXPECT_HAS(csv("a,0,0,0,0.1\na,1,0,0,0.2\n"), "p.csv: line 2: run \"a\" changes its radius");
  EXPECT_HAS(csv("a,nan,0,0\na,1,0,0\n"), "p.csv: line 1: expected");
  EXPECT_HAS(csv("a,1e9,0,0\na,1,0,0\n"), "p.csv: line 1: the vertex lies at");
  EXPECT_HAS(csv("# nothing\n"), "p.csv: no pipe vertices");
  const TempDir dir;
  auto site = [&](const std::string& o) {
    return ErrorOf([&] { (void)ParseSite(SurveySite(o), dir.dir() + "/s.json", dir.dir()); });
  };
  EXPECT_HAS(site(R"({"type": "pipe", "points": [[0, 0, 0], [1, 1, 1]]})"), "obstacles[0].radius: required");
  EXPECT_HAS(site(R"({"type": "pipe", "radius": 0.1, "frame": "local", "points": [[0, 0, 0]]})"),
             "obstacles[0].points: expected at least 2 points");
  EXPECT_HAS(site(R"({"type": "pipe", "radius": 0.1, "points": [[0, 0, 0], [1, 1, 1]]})"),
             "beyond ±10000 m of the site's origin");  // survey frame by default: (0, 0) is far away
}

}  // namespace
