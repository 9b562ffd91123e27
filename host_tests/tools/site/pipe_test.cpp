// Buried pipes: capsules along polylines from the site JSON or CSV, in
// survey coordinates; the map below the closed-form capsule distance; bad
// rows named by line.
#include <gtest/gtest.h>

#include "survey_test_support.hpp"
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
