// Test support for survey data: GeoTIFFs written through GDAL, LAS files and
// LandXML surfaces written byte by byte from the specifications, and exact
// reference distances computed by brute force (not by tools/site).
#pragma once

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cstring>
#include <string>
#include <vector>

#include "core/map/voxel_map.hpp"
#include "site_test_support.hpp"
#include "tools/site/site.hpp"

namespace site_test {

struct TiffSpec {
  int cols = 8, rows = 7;
  double gt[6] = {0, 0.5, 0, 0, 0, -0.5};  // north-up
  int epsg = 32633;                        // 0: no CRS
  bool has_nodata = false;
  double nodata = -9999;
  std::vector<double> values;  // row 0 = first raster row (north when gt[5] < 0)
};

inline void WriteGeoTiff(const std::string& path, const TiffSpec& s) {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  ASSERT_NE(drv, nullptr);
  GDALDataset* ds = drv->Create(path.c_str(), s.cols, s.rows, 1, GDT_Float64, nullptr);
  ASSERT_NE(ds, nullptr);
  double gt[6];
  std::memcpy(gt, s.gt, sizeof gt);
  ds->SetGeoTransform(gt);
  if (s.epsg != 0) {
    OGRSpatialReference srs;
    srs.importFromEPSG(s.epsg);
    ds->SetSpatialRef(&srs);
  }
  GDALRasterBand* b = ds->GetRasterBand(1);
  if (s.has_nodata) b->SetNoDataValue(s.nodata);
  std::vector<double> v = s.values;
  EXPECT_EQ(b->RasterIO(GF_Write, 0, 0, s.cols, s.rows, v.data(), s.cols, s.rows, GDT_Float64, 0, 0), CE_None);
  GDALClose(ds);
}

// Little-endian writer for the LAS tests.
struct ByteWriter {
  std::vector<std::uint8_t> b;
  template <typename T>
  void Put(std::size_t at, T v) {
    if (b.size() < at + sizeof v) b.resize(at + sizeof v, 0);
    std::memcpy(b.data() + at, &v, sizeof v);
  }
};

struct LasSpec {
  int minor = 2, format = 0;
  int record_length = 0;  // 0: the format's minimum
  double scale[3] = {0.001, 0.001, 0.001};
  double offset[3] = {500000, 5400000, 300};
  std::vector<std::array<std::int32_t, 3>> points;
  std::string wkt;  // written as an OGC WKT VLR when not empty
  bool legacy_count = true;
};

inline int MinRecord(int f) {
  const int len[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
  return len[f];
}

// A LAS file per the 1.2/1.3/1.4 specifications (header layout, VLRs,
// point records with X, Y, Z first).
inline std::vector<std::uint8_t> MakeLas(const LasSpec& s) {
  ByteWriter w;
  const std::size_t header = s.minor == 4 ? 375 : s.minor == 3 ? 235 : 227;
  const std::size_t rec = static_cast<std::size_t>(s.record_length ? s.record_length : MinRecord(s.format));
  w.b.assign(header, 0);
  std::memcpy(w.b.data(), "LASF", 4);
  w.Put<std::uint8_t>(24, 1);
  w.Put<std::uint8_t>(25, static_cast<std::uint8_t>(s.minor));
  w.Put<std::uint16_t>(94, static_cast<std::uint16_t>(header));
  std::vector<std::uint8_t> vlr;
  if (!s.wkt.empty()) {
    vlr.assign(54 + s.wkt.size() + 1, 0);
    // Byte by byte: GCC 12 at -O2 loses vlr's size here and reports a memcpy out of bounds.
    const char user_id[] = "LASF_Projection";
    for (std::size_t i = 0; i + 1 < sizeof user_id; ++i) vlr[2 + i] = static_cast<std::uint8_t>(user_id[i]);
    const std::uint16_t id = 2112, len = static_cast<std::uint16_t>(s.wkt.size() + 1);
    std::memcpy(vlr.data() + 18, &id, 2);
    std::memcpy(vlr.data() + 20, &len, 2);
    std::memcpy(vlr.data() + 54, s.wkt.data(), s.wkt.size());
  }
  const std::size_t points_at = header + vlr.size();
  w.Put<std::uint32_t>(96, static_cast<std::uint32_t>(points_at));
  w.Put<std::uint32_t>(100, s.wkt.empty() ? 0u : 1u);
  w.Put<std::uint8_t>(104, static_cast<std::uint8_t>(s.format));
  w.Put<std::uint16_t>(105, static_cast<std::uint16_t>(rec));
  w.Put<std::uint32_t>(107, s.legacy_count ? static_cast<std::uint32_t>(s.points.size()) : 0u);
  for (int a = 0; a < 3; ++a) {
    w.Put<double>(131 + 8 * static_cast<std::size_t>(a), s.scale[a]);
    w.Put<double>(155 + 8 * static_cast<std::size_t>(a), s.offset[a]);
  }
  if (s.minor == 4) w.Put<std::uint64_t>(247, s.points.size());
  w.b.insert(w.b.end(), vlr.begin(), vlr.end());
  for (const auto& p : s.points) {
    const std::size_t at = w.b.size();
    w.b.resize(at + rec, 0xAB);  // the fields after X, Y, Z hold junk the reader must skip
    std::memcpy(w.b.data() + at, p.data(), 12);
  }
  return w.b;
}

inline std::string WktOf(int epsg) {
  OGRSpatialReference srs;
  srs.importFromEPSG(epsg);
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  std::string s = wkt;
  CPLFree(wkt);
  return s;
}

// Capsule distance, closed form.
inline double CapsuleDistance(const Vec3& p, const Vec3& a, const Vec3& b, double r) {
  const Vec3 e = b - a;
  double t = Dot(p - a, e) / Dot(e, e);
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return std::max(0.0, Norm(p - (a + e * t)) - r);
}

// Voxel centres (placed by the core's own view) whose code * δ exceeds the
// reference's exact distance, and the worst excess.
struct Violations {
  std::size_t count = 0, zero_codes = 0;
  double worst = 0;
  Vec3 where;
};
inline Violations MapViolations(const tools::site::SiteMap& map, const std::function<double(const Vec3&)>& exact) {
  auto view = core::VoxelMapView::Create(map.geometry, map.codes.data(), map.codes.size());
  EXPECT_TRUE(view.ok());
  Violations v;
  const auto& g = map.geometry;
  const double delta = g.code_step_um * 1e-6;
  for (std::uint32_t k = 0; k < g.nz; ++k)
    for (std::uint32_t j = 0; j < g.ny; ++j)
      for (std::uint32_t i = 0; i < g.nx; ++i) {
        const core::Vec3Um c = view.value().CentreOf({i, j, k});
        const Vec3 p{c.x * 1e-6, c.y * 1e-6, c.z * 1e-6};
        const double stored = view.value().CodeAt({i, j, k}) * delta;
        if (stored == 0) ++v.zero_codes;
        const double d = exact(p);
        if (stored > d + 1e-9) {
          ++v.count;
          if (stored - d > v.worst) {
            v.worst = stored - d;
            v.where = p;
          }
        }
      }
  return v;
}

// A small site around the local origin, with a site frame in UTM 33N.
inline constexpr double kE0 = 500123.25, kN0 = 5401234.75, kZ0 = 312.5;
inline std::string SurveySite(const std::string& obstacles, const std::string& extra = "",
                              const std::string& crs = "EPSG:32633") {
  return std::string(R"({"format": "stickslip-site/1", "site_frame": {"origin": [500123.25, 5401234.75, 312.5])") +
         (crs.empty() ? "" : R"(, "crs": ")" + crs + "\"") +
         R"(}, "grid": {"origin": [-3.013, -2.987, -2.004], "extent": [5.7, 5.6, 4.4], "voxel": 0.2371, )" +
         R"("code_step": 0.02}, "machine": {"position": [0, 0, 0]}, )" + extra + R"("obstacles": [)" + obstacles + "]}";
}

inline std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

#ifndef EXPECT_HAS
#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)
#endif

}  // namespace site_test
