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

// Pipes are utilities: not in the map, but capsules in µm that the
// controller checks exactly. Both never above the closed-form distance.
TEST(Pipe, PipesFromJsonAndCsvAreUtilitiesOutsideTheMap) {
  const TempDir dir;
  // A run from the CSV (survey coordinates, per-row radius) and one in the JSON.
  dir.Write("pipes.csv",
            "run,easting,northing,elevation,radius\n"
            "water,500121.25,5401233.75,311.5,0.15\n"
            "water,500123.75,5401235.25,311.25,0.15\n"
            "water,500124.75,5401236.25,312.0,0.15\n");
  const auto site = ParseSite(SurveySite(R"({"type": "pipe", "name": "water", "file": "pipes.csv"},
    {"type": "pipe", "name": "gas", "radius": 0.08, "frame": "local", "points": [[-2, 1.5, -0.6], [2, -1.5, -0.4]]},
    {"type": "box", "name": "kerb", "position": [0, 0, 1.8], "size": [0.5, 0.5, 0.5]})"),
                              dir.dir() + "/s.json", dir.dir());
  ASSERT_EQ(site.utilities.size(), 2u);
  ASSERT_EQ(site.obstacles.size(), 1u) << "only the kerb is in the map";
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
  // The map holds the kerb alone: inside the gas pipe its code is far from 0.
  const auto& g = map.geometry;
  const auto at = [&](const Vec3& p) {
    const auto idx = [&](double v, std::int32_t o, std::uint16_t n) {
      return std::min<std::size_t>(n - 1, static_cast<std::size_t>((v * 1e6 - o) / g.voxel_um));
    };
    return map.codes[(idx(p.z, g.origin_um.z, g.nz) * g.ny + idx(p.y, g.origin_um.y, g.ny)) * g.nx +
                     idx(p.x, g.origin_um.x, g.nx)];
  };
  EXPECT_GT(at({0, 0, -0.5}) * g.code_step_um * 1e-6, 1.5) << "the pipe's centre is 2 m from the kerb";
  const std::vector<core::CapsuleUm> capsules = tools::site::UtilityCapsulesUm(site);
  ASSERT_EQ(capsules.size(), 3u);
  std::vector<core::PreparedCapsule> prepared(capsules.size());
  for (std::size_t i = 0; i < capsules.size(); ++i) ASSERT_TRUE(core::PrepareCapsule(capsules[i], prepared[i]));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-3, 3);
  int near = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p{u(rng), u(rng), u(rng) / 2 - 0.8};
    const double truth = exact(p);
    ASSERT_NEAR(site.UtilityDistance(p), truth, 1e-9);
    const core::Vec3Um pu{static_cast<std::int32_t>(std::lround(p.x * 1e6)),
                          static_cast<std::int32_t>(std::lround(p.y * 1e6)),
                          static_cast<std::int32_t>(std::lround(p.z * 1e6))};
    std::int32_t got = INT32_MAX;
    for (const auto& c : prepared) got = std::min(got, core::SphereCapsuleClearanceUm(pu, 0, c));
    // Never above the truth (the point rounded to µm moves it by 0.87 µm at most); tight to 0.1 mm.
    const double truth_um = std::max(truth * 1e6, 0.0);
    if (truth > 0) {
      ASSERT_LE(got, truth_um + 0.87) << i;
      ASSERT_GE(got, truth_um - 100) << i;
      near += truth < 0.3;
    } else {
      ASSERT_LE(got, 1) << i << " inside a pipe";
    }
  }
  EXPECT_GT(near, 100);
}

// Ends beyond the controller's ±268 m are refused, naming the pipe.
TEST(Pipe, EndsBeyondTheControllersRangeAreRefused) {
  const auto site = ParseSite(SurveySite(R"({"type": "pipe", "name": "long main", "radius": 0.2, "frame": "local",
    "points": [[0, 0, -1], [300, 0, -1]]})"),
                              "/tmp/s.json", "/tmp");
  EXPECT_HAS(ErrorOf([&] { (void)tools::site::UtilityCapsulesUm(site); }),
             "pipe \"long main\" segment 0: an end lies beyond 268 m");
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
    ASSERT_NEAR(site.UtilityDistance(p), exact, 1e-9);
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
