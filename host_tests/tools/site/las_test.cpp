// The LAS reader against files written from the specification: every
// version and point format, the scale and offset applied in double
// precision, the 64-bit count of 1.4, the CRS from the WKT record, and every
// bad header named by its field.
#include <gtest/gtest.h>

#include "survey_test_support.hpp"
#include "tools/site/las_files.hpp"
#include "tools/site/site.hpp"

namespace {

using namespace site_test;
using tools::site::LasMinRecordLength;
using tools::site::ParseLas;
using tools::site::ParseSite;

LasSpec Spec(int minor, int format) {
  LasSpec s;
  s.minor = minor;
  s.format = format;
  s.points = {{123250, 1234750, 12500}, {-5, 7, -3}, {2147483647, -2147483647 - 1, 0}};
  s.offset[0] = 500000;
  s.offset[1] = 5400000;
  s.offset[2] = 300;
  return s;
}

TEST(Las, EveryVersionAndPointFormatReadsTheSameCoordinates) {
  const std::pair<int, int> cases[] = {{2, 0}, {2, 1}, {2, 2}, {2, 3}, {3, 4}, {3, 5}, {4, 0},
                                       {4, 3}, {4, 6}, {4, 7}, {4, 8}, {4, 9}, {4, 10}};
  for (const auto& [minor, format] : cases) {
    SCOPED_TRACE("LAS 1." + std::to_string(minor) + " format " + std::to_string(format));
    LasSpec s = Spec(minor, format);
    s.points.pop_back();                      // keep within range of the local frame
    s.record_length = MinRecord(format) + 3;  // extra bytes per record are allowed
    s.legacy_count = format < 6;
    const auto cloud = ParseLas(MakeLas(s), "scan.las", 1e9, {kE0, kN0, kZ0});
    ASSERT_EQ(cloud.points.size(), 2u);
    EXPECT_EQ(cloud.point_format, format);
    // 123250 mm + 500000 m - 500123.25 m = 0 exactly; 1234750 mm + 5400000 - 5401234.75 = 0.
    EXPECT_NEAR(cloud.points[0].x, 0.0, 1e-9);
    EXPECT_NEAR(cloud.points[0].y, 0.0, 1e-9);
    EXPECT_NEAR(cloud.points[0].z, 12.5 + 300 - kZ0, 1e-9);
    EXPECT_NEAR(cloud.points[1].x, -0.005 + 500000 - kE0, 1e-9);
    EXPECT_NEAR(cloud.points[1].y, 0.007 + 5400000 - kN0, 1e-9);
  }
  EXPECT_EQ(LasMinRecordLength(0), 20);
  EXPECT_EQ(LasMinRecordLength(10), 67);
}

TEST(Las, ScaleAndOffsetAreAppliedInDoublePrecision) {
  // 0.1 mm on a 5,400 km northing: float would lose it, double keeps it.
  LasSpec s = Spec(2, 1);
  s.scale[0] = s.scale[1] = s.scale[2] = 0.0001;
  s.offset[0] = kE0;
  s.offset[1] = kN0;
  s.offset[2] = kZ0;
  s.points = {{1, 3, -7}};
  const auto cloud = ParseLas(MakeLas(s), "fine.las", 1e9, {kE0, kN0, kZ0});
  // Within a few ulps of the survey coordinates (~1 nm); a float holds
  // 5,401,234 m only to 0.5 m.
  EXPECT_NEAR(cloud.points[0].x, 0.0001, 1e-9);
  EXPECT_NEAR(cloud.points[0].y, 0.0003, 2e-9);
  EXPECT_NEAR(cloud.points[0].z, -0.0007, 1e-9);
}

TEST(Las, BadHeadersNameTheField) {
  auto err = [](const std::vector<std::uint8_t>& b) {
    return ErrorOf([&] { (void)ParseLas(b, "bad.las", 1e9, {kE0, kN0, kZ0}); });
  };
  LasSpec ok = Spec(2, 1);
  ok.points.pop_back();
  auto bytes = MakeLas(ok);
  {
    auto b = bytes;
    b[0] = 'X';
    EXPECT_HAS(err(b), "bad.las: byte offset 0: expected the LAS signature \"LASF\"");
  }
  EXPECT_HAS(err({bytes.begin(), bytes.begin() + 100}), "bad.las: header: truncated: 100 bytes");
  {
    auto b = bytes;
    b[25] = 1;
    EXPECT_HAS(err(b), "bad.las: header (version, byte offset 24): LAS version 1.1");
  }
  {
    auto b = bytes;
    b[104] = 0x81;  // LAZ sets the top bits of the format
    EXPECT_HAS(err(b), "the points are LAZ-compressed; LAZ is not read: decompress it first");
  }
  {
    auto b = bytes;
    b[104] = 6;  // format 6 needs 1.4
    EXPECT_HAS(err(b), "point format 6 in LAS 1.2");
  }
  {
    auto b = bytes;
    b[105] = 19;
    EXPECT_HAS(err(b), "header (point record length, byte offset 105): 19 bytes; point format 1 needs at least 28");
  }
  // Truncated points: one record short.
  EXPECT_HAS(err({bytes.begin(), bytes.end() - 1}),
             "truncated: the header says 2 points of 28 bytes, the file holds 1");
  {
    auto b = bytes;
    const double zero = 0;
    std::memcpy(b.data() + 139, &zero, 8);
    EXPECT_HAS(err(b), "header (y scale factor): 0; expected a positive number");
    const double nan = std::nan("");
    std::memcpy(b.data() + 139, &nan, 8);
    EXPECT_HAS(err(b), "header (y scale factor): nan");
  }
  {
    auto b = bytes;
    const std::uint32_t far = 1000;
    std::memcpy(b.data() + 96, &far, 4);
    EXPECT_HAS(err(b), "header (offset to point data, byte offset 96): offset 1000");
  }
  {
    auto b = bytes;
    const std::uint32_t vlrs = 3;
    std::memcpy(b.data() + 100, &vlrs, 4);
    EXPECT_HAS(err(b), "bad.las: VLR 0 (byte offset 227): the variable length record runs past");
  }
  {
    LasSpec four = Spec(4, 6);
    four.points.pop_back();
    auto b = MakeLas(four);
    const std::uint32_t legacy = 5;
    std::memcpy(b.data() + 107, &legacy, 4);
    EXPECT_HAS(err(b), "the legacy point count 5 disagrees with the 64-bit count 2");
    const std::uint64_t huge = 1ull << 40;
    const std::uint32_t none = 0;
    std::memcpy(b.data() + 107, &none, 4);
    std::memcpy(b.data() + 247, &huge, 8);
    EXPECT_HAS(err(b), "truncated: the header says 1099511627776 points");
  }
  // A point far from the site: its index and byte offset.
  EXPECT_HAS(err(MakeLas(Spec(2, 0))), "bad.las: point 2 (byte offset 267): coordinate x");
  // The memory budget before anything is reserved.
  EXPECT_HAS(ErrorOf([&] { (void)ParseLas(bytes, "big.las", 150, {}); }), "2 points need about");
}

TEST(Las, SiteLoadsLasChecksItsCrsAndRefusesLaz) {
  const TempDir dir;
  LasSpec s = Spec(4, 6);
  s.points.pop_back();
  s.wkt = WktOf(32633);
  dir.WriteBytes("scan.las", MakeLas(s));
  const auto site = ParseSite(SurveySite(R"({"type": "point_cloud", "file": "scan.las", "radius": 0.05})"),
                              dir.dir() + "/s.json", dir.dir());
  EXPECT_NEAR(site.obstacles[0]->Distance({0, 0, 0.5}), 0.5 - 0.05 - (12.5 + 300 - kZ0), 1e-9);
  EXPECT_HAS(site.data_notes.back(), "EPSG:32633");
  s.wkt = WktOf(32632);
  dir.WriteBytes("zone32.las", MakeLas(s));
  EXPECT_HAS(ErrorOf([&] {
               (void)ParseSite(SurveySite(R"({"type": "point_cloud", "file": "zone32.las"})"), dir.dir() + "/s.json",
                               dir.dir());
             }),
             "zone32.las: CRS (VLR): its coordinate reference system is WGS 84 / UTM zone 32N");
  dir.WriteBytes("scan.laz", MakeLas(s));
  EXPECT_HAS(ErrorOf([&] {
               (void)ParseSite(SurveySite(R"({"type": "point_cloud", "file": "scan.laz"})"), dir.dir() + "/s.json",
                               dir.dir());
             }),
             "scan.laz: LAZ (compressed LAS) is not read");
}

TEST(Las, MapIsConservativeForAScan) {
  const TempDir dir;
  LasSpec s = Spec(3, 1);
  s.points.clear();
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::int32_t> u(-1500, 1500);
  std::vector<Vec3> ref;
  for (int i = 0; i < 60; ++i) {
    const std::array<std::int32_t, 3> p{123250 + u(rng), 1234750 + u(rng), 12500 + u(rng) / 2};
    s.points.push_back(p);
    ref.push_back({p[0] * 0.001 + 500000 - kE0, p[1] * 0.001 + 5400000 - kN0, p[2] * 0.001 + 300 - kZ0});
  }
  dir.WriteBytes("scan.las", MakeLas(s));
  const auto site = ParseSite(SurveySite(R"({"type": "point_cloud", "file": "scan.las", "radius": 0.1})"),
                              dir.dir() + "/s.json", dir.dir());
  tools::site::MapOptions opt;
  opt.slack_samples = 0;
  const auto map = tools::site::GenerateSiteMap(site, opt);
  const auto v = MapViolations(map, [&](const Vec3& p) {
    double best = 1e300;
    for (const auto& q : ref) best = std::min(best, Norm(p - q));
    return std::max(0.0, best - 0.1);
  });
  EXPECT_EQ(v.count, 0u) << v.worst;
}

}  // namespace
