// Rasters through GDAL and the site frame: a GeoTIFF in UTM coordinates
// lands in the local frame exactly, NODATA is refused or filled as asked
// (and said), a CRS that is not the site's is refused, bad rasters name the
// file and the place, and the map stays below the exact distance.
#include <gtest/gtest.h>

#include <fstream>

#include "survey_test_support.hpp"
#include "tools/site/obstacles.hpp"
#include "tools/site/raster_files.hpp"
#include "tools/site/site.hpp"

namespace {

using namespace site_test;
using tools::site::GenerateSiteMap;
using tools::site::MapOptions;
using tools::site::ParseSite;
using tools::site::Site;

// An 8 x 7 DEM whose pixel corners start 2.6 m west and 2.4 m north of the
// site origin... in UTM 33N, with pixels of 0.7 m.
TiffSpec Dem(std::uint32_t seed) {
  TiffSpec s;
  s.gt[0] = kE0 - 2.6;
  s.gt[1] = 0.7;
  s.gt[3] = kN0 + 2.5;
  s.gt[5] = -0.7;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> h(-0.8, 0.3);
  for (int i = 0; i < s.cols * s.rows; ++i) s.values.push_back(kZ0 + h(rng));
  return s;
}

// The solid below the raster's triangulated surface, by brute force over
// its boundary triangles (built here from the pixel centres).
struct RefHeightfield {
  double x0, y0, cell, bottom;
  int cols, rows;
  std::vector<double> h;  // north row first, local heights
  Vec3 S(int c, int r_south) const {
    return {x0 + c * cell, y0 + r_south * cell, h[static_cast<std::size_t>((rows - 1 - r_south) * cols + c)]};
  }
  std::vector<Triangle> Boundary() const {
    std::vector<Triangle> t;
    auto low = [this](Vec3 v) { return Vec3{v.x, v.y, bottom}; };
    auto wall = [&](Vec3 a, Vec3 b) {
      t.push_back({a, low(a), low(b)});
      t.push_back({a, low(b), b});
    };
    for (int r = 0; r + 1 < rows; ++r)
      for (int c = 0; c + 1 < cols; ++c) {
        t.push_back({S(c, r), S(c + 1, r), S(c + 1, r + 1)});
        t.push_back({S(c, r), S(c + 1, r + 1), S(c, r + 1)});
        t.push_back({low(S(c, r)), low(S(c + 1, r + 1)), low(S(c + 1, r))});
        t.push_back({low(S(c, r)), low(S(c, r + 1)), low(S(c + 1, r + 1))});
      }
    for (int c = 0; c + 1 < cols; ++c) {
      wall(S(c, 0), S(c + 1, 0));
      wall(S(c, rows - 1), S(c + 1, rows - 1));
    }
    for (int r = 0; r + 1 < rows; ++r) {
      wall(S(0, r), S(0, r + 1));
      wall(S(cols - 1, r), S(cols - 1, r + 1));
    }
    return t;
  }
  bool Inside(const Vec3& p) const {
    const double u = (p.x - x0) / cell, v = (p.y - y0) / cell;
    if (u < 0 || v < 0 || u > cols - 1 || v > rows - 1 || p.z < bottom) return false;
    const int i = std::min(static_cast<int>(u), cols - 2), j = std::min(static_cast<int>(v), rows - 2);
    const double fu = u - i, fv = v - j;
    const double h00 = S(i, j).z, h10 = S(i + 1, j).z, h11 = S(i + 1, j + 1).z, h01 = S(i, j + 1).z;
    const double top = fu >= fv ? h00 + fu * (h10 - h00) + fv * (h11 - h10) : h00 + fv * (h01 - h00) + fu * (h11 - h01);
    return p.z <= top;
  }
};

TEST(Raster, GeoTiffInSurveyCoordinatesLandsInTheLocalFrame) {
  const TempDir dir;
  const TiffSpec dem = Dem(1);
  WriteGeoTiff(dir.dir() + "/dem.tif", dem);
  const Site site = ParseSite(SurveySite(R"({"type": "heightfield", "file": "dem.tif", "bottom_z": -1.6})"),
                              dir.dir() + "/s.json", dir.dir());
  ASSERT_EQ(site.obstacles.size(), 1u);
  const auto b = site.obstacles[0]->Bounds();
  // Pixel centres: 2.6 m west of the origin plus half a pixel.
  EXPECT_NEAR(b.min.x, -2.6 + 0.35, 1e-9);
  EXPECT_NEAR(b.max.y, 2.5 - 0.35, 1e-9);
  EXPECT_NEAR(b.min.y, 2.5 - 0.35 - 6 * 0.7, 1e-9);
  // The north-west sample's height, shifted by the origin's elevation.
  EXPECT_NEAR(b.max.z, *std::max_element(dem.values.begin(), dem.values.end()) - kZ0, 1e-9);
  ASSERT_FALSE(site.data_notes.empty());
  EXPECT_HAS(site.data_notes[0], "EPSG:32633");
}

TEST(Raster, MapIsConservativeForAGeoTiffObstacle) {
  const TempDir dir;
  const TiffSpec dem = Dem(2);
  WriteGeoTiff(dir.dir() + "/dem.tif", dem);
  const Site site = ParseSite(SurveySite(R"({"type": "heightfield", "file": "dem.tif", "bottom_z": -1.6})"),
                              dir.dir() + "/s.json", dir.dir());
  RefHeightfield ref{-2.6 + 0.35, 2.5 - 0.35 - 6 * 0.7, 0.7, -1.6, 8, 7, {}};
  for (double v : dem.values) ref.h.push_back(v - kZ0);
  const auto boundary = ref.Boundary();
  MapOptions opt;
  opt.slack_samples = 0;
  const auto map = GenerateSiteMap(site, opt);
  const auto v = MapViolations(map, [&](const Vec3& p) {
    if (ref.Inside(p)) return 0.0;
    double best = 1e300;
    for (const auto& t : boundary) best = std::min(best, tools::mesh::PointTriangleDistance(p, t));
    return best;
  });
  EXPECT_EQ(v.count, 0u) << v.worst << " at " << v.where.x << " " << v.where.y << " " << v.where.z;
  EXPECT_GT(v.zero_codes, 0u);
}

TEST(Raster, NodataIsRefusedByDefaultOrFilledHighAsAsked) {
  const TempDir dir;
  TiffSpec dem = Dem(3);
  dem.has_nodata = true;
  dem.values[9] = dem.nodata;
  dem.values[20] = std::nan("");  // NaN counts as missing too
  WriteGeoTiff(dir.dir() + "/holes.tif", dem);
  const std::string refused = ErrorOf([&] {
    (void)ParseSite(SurveySite(R"({"type": "heightfield", "file": "holes.tif"})"), dir.dir() + "/s.json", dir.dir());
  });
  EXPECT_HAS(refused, "holes.tif: row 1 from the north, column 1: 2 NODATA sample(s)");
  const Site filled = ParseSite(SurveySite(R"({"type": "heightfield", "file": "holes.tif", "nodata": "highest"})"),
                                dir.dir() + "/s.json", dir.dir());
  double highest = -1e300;
  for (double h : dem.values)
    if (std::isfinite(h) && h != dem.nodata) highest = std::max(highest, h);
  ASSERT_EQ(filled.data_notes.size(), 2u);
  EXPECT_HAS(filled.data_notes[1], "2 NODATA sample(s)");
  EXPECT_HAS(filled.data_notes[1], "filled with the highest sample");
  // The filled cell is solid up to the highest height: a point just below it
  // over the hole is inside.
  const double x = -2.6 + 0.35 + 1 * 0.7, y = 2.5 - 0.35 - 1 * 0.7;
  EXPECT_TRUE(filled.obstacles[0]->Inside({x, y, highest - kZ0 - 1e-6}));
  const Site given = ParseSite(SurveySite(R"({"type": "heightfield", "file": "holes.tif", "nodata": 1.5})"),
                               dir.dir() + "/s.json", dir.dir());
  EXPECT_TRUE(given.obstacles[0]->Inside({x, y, 1.5 - 1e-6}));
  EXPECT_FALSE(given.obstacles[0]->Inside({x, y, 1.5 + 1e-6}));
  // The soil takes the same policy.
  const Site soil = ParseSite(SurveySite("", R"("soil": {"heightfield": "holes.tif", "nodata": "highest"}, )"),
                              dir.dir() + "/s.json", dir.dir());
  EXPECT_NEAR(soil.soil.SurfaceZ(x, y), highest - kZ0, 1e-9);
}

TEST(Raster, AscNodataCanBeFilledToo) {
  const TempDir dir;
  dir.Write("g.asc",
            "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 0.5\nNODATA_value -9999\n"
            "0 1 -9999\n0.5 0.25 0\n");
  const auto err = ErrorOf([&] {
    (void)ParseSite(SurveySite(R"({"type": "heightfield", "file": "g.asc", "frame": "local"})"), dir.dir() + "/s.json",
                    dir.dir());
  });
  EXPECT_HAS(err, "g.asc: line 7: NODATA value -9999");
  const Site s =
      ParseSite(SurveySite(R"({"type": "heightfield", "file": "g.asc", "frame": "local", "nodata": "highest"})"),
                dir.dir() + "/s.json", dir.dir());
  EXPECT_TRUE(s.obstacles[0]->Inside({1.25, 0.75, 0.99}));
}

TEST(Raster, SurveyAscAndXyzAreShiftedInDoublePrecision) {
  const TempDir dir;
  dir.Write("g.asc",
            "ncols 2\nnrows 2\nxllcenter 500124.25\nyllcenter 5401235.25\ncellsize 0.5\n"
            "313 313\n313 313\n");
  dir.Write("p.xyz", "500124.125 5401233.875 312.75\n");
  const Site s = ParseSite(SurveySite(R"({"type": "heightfield", "file": "g.asc", "bottom_z": -1},
                                         {"type": "point_cloud", "file": "p.xyz"})"),
                           dir.dir() + "/s.json", dir.dir());
  const auto b = s.obstacles[0]->Bounds();
  EXPECT_EQ(b.min.x, 1.0);
  EXPECT_EQ(b.min.y, 0.5);
  EXPECT_EQ(b.max.z, 0.5);
  const auto c = s.obstacles[1]->Bounds();
  EXPECT_EQ(c.min.x, 0.875);
  EXPECT_EQ(c.min.y, -0.875);
  EXPECT_EQ(c.min.z, 0.25);
}

TEST(Raster, ACrsThatIsNotTheSitesIsRefused) {
  const TempDir dir;
  TiffSpec dem = Dem(4);
  dem.epsg = 32632;
  WriteGeoTiff(dir.dir() + "/utm32.tif", dem);
  const auto err = ErrorOf([&] {
    (void)ParseSite(SurveySite(R"({"type": "heightfield", "file": "utm32.tif"})"), dir.dir() + "/s.json", dir.dir());
  });
  EXPECT_HAS(err, "utm32.tif: CRS: its coordinate reference system is WGS 84 / UTM zone 32N (EPSG:32632)");
  EXPECT_HAS(err, "the site's (site_frame.crs) is WGS 84 / UTM zone 33N (EPSG:32633)");
  // A CRS in degrees is refused even without a site CRS.
  dem.epsg = 4326;
  WriteGeoTiff(dir.dir() + "/wgs84.tif", dem);
  EXPECT_HAS(ErrorOf([&] {
               (void)ParseSite(SurveySite(R"({"type": "heightfield", "file": "wgs84.tif"})", "", ""),
                               dir.dir() + "/s.json", dir.dir());
             }),
             "wgs84.tif: CRS: its CRS WGS 84 (EPSG:4326) is not projected");
  // An unreadable site CRS names the key.
  EXPECT_HAS(ErrorOf([&] { (void)ParseSite(SurveySite("", "", "EPSG:99999999"), dir.dir() + "/s.json", dir.dir()); }),
             "site_frame.crs: cannot read the coordinate reference system");
  // "survey" without a site frame.
  dir.Write("g.asc", "ncols 2\nnrows 2\nxllcenter 0\nyllcenter 0\ncellsize 0.5\n0 0\n0 0\n");
  EXPECT_HAS(
      ErrorOf([&] {
        (void)ParseSite(
            R"({"format": "stickslip-site/1", "grid": {"origin": [-2, -2, -2], "extent": [4, 4, 4], "voxel": 0.2}, "machine": {"position": [0, 0, 0]}, "obstacles": [{"type": "heightfield", "file": "g.asc", "frame": "survey"}]})",
            dir.dir() + "/s.json", dir.dir());
      }),
      "obstacles[0].frame: \"survey\" needs a site_frame");
}

TEST(Raster, BadRastersNameTheFileAndThePlace) {
  const TempDir dir;
  auto load = [&](const std::string& file, const std::string& extra = "") {
    return ErrorOf([&] {
      (void)ParseSite(SurveySite(R"({"type": "heightfield", "file": ")" + file + "\"" + extra + "}"),
                      dir.dir() + "/s.json", dir.dir());
    });
  };
  dir.Write("text.tif", "this is not a tiff\n");
  EXPECT_HAS(load("text.tif"), "text.tif: GDAL cannot read it as a raster");
  TiffSpec big = Dem(5);
  big.cols = 400;
  big.rows = 300;
  big.values.assign(400 * 300, kZ0);
  WriteGeoTiff(dir.dir() + "/big.tif", big);
  {
    // Cut the file to a third: GDAL opens it and fails on a row.
    std::ifstream in(dir.dir() + "/big.tif", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    dir.Write("cut.tif", bytes.substr(0, bytes.size() / 3));
  }
  const std::string cut = load("cut.tif");
  EXPECT_HAS(cut, "cut.tif: ");
  EXPECT_TRUE(cut.find("band 1, row ") != std::string::npos || cut.find("GDAL cannot read") != std::string::npos)
      << cut;
  TiffSpec rotated = Dem(6);
  rotated.gt[2] = 0.01;
  WriteGeoTiff(dir.dir() + "/rot.tif", rotated);
  EXPECT_HAS(load("rot.tif"), "rot.tif: geotransform: the raster is rotated or sheared");
  TiffSpec oblong = Dem(7);
  oblong.gt[5] = -0.5;
  WriteGeoTiff(dir.dir() + "/oblong.tif", oblong);
  EXPECT_HAS(load("oblong.tif"), "oblong.tif: geotransform: pixels are 0.7 x -0.5 m; expected square pixels");
  TiffSpec far = Dem(8);
  far.gt[0] = kE0 + 20000;
  WriteGeoTiff(dir.dir() + "/far.tif", far);
  EXPECT_HAS(load("far.tif"), "far.tif: geotransform: the raster's samples span x");
  TiffSpec tall = Dem(9);
  tall.values[3] = 1e9;
  WriteGeoTiff(dir.dir() + "/tall.tif", tall);
  EXPECT_HAS(load("tall.tif"), "tall.tif: band 1, row 0, column 3: height 1000000000 is out of range");
  EXPECT_HAS(load("big.tif", R"(, "band": 2)"), "big.tif: header: no band 2");
  EXPECT_HAS(ErrorOf([&] {
               (void)ParseSite(SurveySite(R"({"type": "heightfield", "file": "big.tif"})"), dir.dir() + "/s.json",
                               dir.dir(), 1e6);
             }),
             "big.tif: header: 400 x 300 samples need about 24.0 MB");
  TiffSpec all = Dem(10);
  all.has_nodata = true;
  all.values.assign(all.values.size(), all.nodata);
  WriteGeoTiff(dir.dir() + "/empty.tif", all);
  EXPECT_HAS(load("empty.tif", R"(, "nodata": "highest")"), "empty.tif: every sample is NODATA");
}

}  // namespace
