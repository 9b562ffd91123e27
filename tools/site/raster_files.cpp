#include "tools/site/raster_files.hpp"

#include <cpl_error.h>
#include <gdal_priv.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>

#include "tools/common/tool_error.hpp"

namespace tools::site {
namespace {

constexpr int kMaxRasterSide = 100000;

std::string Num(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.10g", v);
  return s;
}

// GDAL's last error, or what to say when it gave none.
std::string GdalMessage(const char* fallback) {
  const char* m = CPLGetLastErrorMsg();
  return (m && *m) ? std::string(m) : std::string(fallback);
}

// GDAL's messages go into our errors, never onto stderr.
struct QuietGdal {
  QuietGdal() {
    static std::once_flag once;
    std::call_once(once, [] { GDALAllRegister(); });
    CPLPushErrorHandler(CPLQuietErrorHandler);
    CPLErrorReset();
  }
  ~QuietGdal() { CPLPopErrorHandler(); }
  QuietGdal(const QuietGdal&) = delete;
  QuietGdal& operator=(const QuietGdal&) = delete;
};

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};

// Sample spacing and origin from the geotransform: north-up, square pixels.
struct Placement {
  double cell = 0, west_centre = 0, south_centre = 0;
  bool south_first = false;  // row 0 is the southern row
};

Placement PlaceRaster(const double gt[6], int rows, const std::string& path) {
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(gt[i]) || std::fabs(gt[i]) > kMaxSurveyCoordM) {
      throw ToolError(path, "geotransform",
                      "coefficient " + std::to_string(i) + " = " + Num(gt[i]) + " is not a finite coordinate within ±" +
                          Num(kMaxSurveyCoordM) + " m");
    }
  }
  if (gt[2] != 0 || gt[4] != 0) {
    throw ToolError(path, "geotransform",
                    "the raster is rotated or sheared (terms " + Num(gt[2]) + ", " + Num(gt[4]) +
                        "); expected north-up: warp it first (gdalwarp)");
  }
  const double dx = gt[1], dy = std::fabs(gt[5]);
  if (!(dx > 0 && dx <= 1e4) || !(std::fabs(dx - dy) <= 1e-9 * dx)) {
    throw ToolError(path, "geotransform",
                    "pixels are " + Num(gt[1]) + " x " + Num(gt[5]) +
                        " m; expected square pixels of (0, 10000] m, west to east (gdalwarp -tr to resample)");
  }
  Placement p;
  p.cell = dx;
  p.west_centre = gt[0] + dx / 2;
  p.south_first = gt[5] > 0;
  p.south_centre = p.south_first ? gt[3] + dy / 2 : gt[3] - dy * (static_cast<double>(rows) - 0.5);
  return p;
}

// The band's values into g (north row first), NODATA and NaN as NaN;
// heights shifted by dz and bounded.
void ReadBand(GDALRasterBand& band, const Placement& place, double dz, const std::string& path, HeightGrid& g) {
  int has_nodata = 0;
  const double nodata = band.GetNoDataValue(&has_nodata);
  int has_scale = 0, has_offset = 0;
  const double scale = band.GetScale(&has_scale), offset = band.GetOffset(&has_offset);
  const double s = has_scale && std::isfinite(scale) ? scale : 1.0,
               o = has_offset && std::isfinite(offset) ? offset : 0.0;
  g.heights.assign(g.cols * g.rows, 0.0);
  std::vector<double> row(g.cols);
  for (std::size_t r = 0; r < g.rows; ++r) {
    CPLErrorReset();
    if (band.RasterIO(GF_Read, 0, static_cast<int>(r), static_cast<int>(g.cols), 1, row.data(),
                      static_cast<int>(g.cols), 1, GDT_Float64, 0, 0) != CE_None) {
      throw ToolError(path, "band " + std::to_string(band.GetBand()) + ", row " + std::to_string(r),
                      "cannot read the raster (truncated or corrupt file?): " + GdalMessage("read failed"));
    }
    const std::size_t dest = place.south_first ? g.rows - 1 - r : r;
    for (std::size_t c = 0; c < g.cols; ++c) {
      const double raw = row[c];
      double h = (has_nodata && raw == nodata) || std::isnan(raw) ? NAN : raw * s + o - dz;
      if (std::isinf(h) || (std::isfinite(h) && !(std::fabs(h) <= kMaxDataCoordM))) {
        throw ToolError(
            path,
            "band " + std::to_string(band.GetBand()) + ", row " + std::to_string(r) + ", column " + std::to_string(c),
            "height " + Num(raw) + " is out of range: expected within ±" + Num(kMaxDataCoordM) +
                " m of the site's origin");
      }
      g.heights[dest * g.cols + c] = h;
    }
  }
}

void CheckFootprint(const HeightGrid& g, const std::string& path) {
  const double lo[2] = {g.x0, g.y0}, hi[2] = {g.XMax(), g.YMax()};
  for (int a = 0; a < 2; ++a) {
    if (!(std::fabs(lo[a]) <= kMaxDataCoordM && std::fabs(hi[a]) <= kMaxDataCoordM)) {
      throw ToolError(path, "geotransform",
                      std::string("the raster's samples span ") + "xy"[a] + " = " + Num(lo[a]) + " to " + Num(hi[a]) +
                          " m in the local frame; expected within ±" + Num(kMaxDataCoordM) +
                          " m (is site_frame.origin right, or should the file have \"frame\": \"survey\"?)");
    }
  }
}

}  // namespace

HeightGrid LoadRasterGrid(const std::string& path, const RasterRequest& req, std::string* crs_found) {
  const QuietGdal quiet;
  std::unique_ptr<GDALDataset, DatasetCloser> ds(
      GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
  if (!ds) throw ToolError(path, "", "GDAL cannot read it as a raster: " + GdalMessage("unknown format"));
  const int cols = ds->GetRasterXSize(), rows = ds->GetRasterYSize();
  if (cols < 2 || rows < 2 || cols > kMaxRasterSide || rows > kMaxRasterSide) {
    throw ToolError(
        path, "header",
        "raster of " + std::to_string(cols) + " x " + std::to_string(rows) + " pixels; expected 2 to 100000 a side");
  }
  if (req.band < 1 || req.band > ds->GetRasterCount()) {
    throw ToolError(path, "header",
                    "no band " + std::to_string(req.band) + ": the raster has " + std::to_string(ds->GetRasterCount()));
  }
  double gt[6];
  if (ds->GetGeoTransform(gt) != CE_None) {
    throw ToolError(path, "header", "the raster has no geotransform: where its pixels lie is unknown");
  }
  std::string crs;
  if (const OGRSpatialReference* srs = ds->GetSpatialRef()) {
    char* wkt = nullptr;
    if (srs->exportToWkt(&wkt) == OGRERR_NONE && wkt) crs = wkt;
    CPLFree(wkt);
  }
  if (req.frame) {
    const std::string found = RequireSiteCrs(*req.frame, crs, path, "CRS");
    if (crs_found) *crs_found = found;
  }
  RequireMetricCrs(crs, path, "CRS");
  const double memory = kAscBytesPerSample * static_cast<double>(cols) * static_cast<double>(rows);
  if (memory > req.max_bytes) {
    throw ToolError(path, "header",
                    std::to_string(cols) + " x " + std::to_string(rows) + " samples need about " + FormatBytes(memory) +
                        " of working memory, over what is left of the memory budget (" + FormatBytes(req.max_bytes) +
                        "); resample (gdalwarp -tr) or crop (gdal_translate -projwin), or raise --memory-budget");
  }
  const Placement place = PlaceRaster(gt, rows, path);
  const Vec3 shift = req.survey && req.frame ? req.frame->origin_m : Vec3{};
  HeightGrid g;
  g.cols = static_cast<std::size_t>(cols);
  g.rows = static_cast<std::size_t>(rows);
  g.cell = place.cell;
  g.x0 = place.west_centre - shift.x;  // double precision, before anything else
  g.y0 = place.south_centre - shift.y;
  CheckFootprint(g, path);
  ReadBand(*ds->GetRasterBand(req.band), place, shift.z, path, g);
  return g;
}

std::string ApplyNodata(HeightGrid& g, const NodataPolicy& policy, const std::string& path) {
  std::size_t missing = 0, first = 0;
  double highest = -kMaxDataCoordM - 1;
  for (std::size_t i = 0; i < g.heights.size(); ++i) {
    if (std::isnan(g.heights[i])) {
      if (missing++ == 0) first = i;
    } else {
      highest = std::max(highest, g.heights[i]);
    }
  }
  if (missing == 0) return "";
  const std::string cell =
      "row " + std::to_string(first / g.cols) + " from the north, column " + std::to_string(first % g.cols);
  if (missing == g.heights.size()) throw ToolError(path, "", "every sample is NODATA: there is no surface");
  if (policy.mode == NodataPolicy::Mode::kRefuse) {
    throw ToolError(path, cell,
                    std::to_string(missing) +
                        " NODATA sample(s), the first here; fill the grid, or set \"nodata\" "
                        "to \"highest\" or to a height (docs/site-format.md)");
  }
  const double fill = policy.mode == NodataPolicy::Mode::kHighest ? highest : policy.value_m;
  for (double& h : g.heights) {
    if (std::isnan(h)) h = fill;
  }
  return std::to_string(missing) + " NODATA sample(s) (the first at " + cell + ") filled with " +
         (policy.mode == NodataPolicy::Mode::kHighest ? "the highest sample, " : "the given height, ") + Num(fill) +
         " m";
}

}  // namespace tools::site
