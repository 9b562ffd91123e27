// Rasters through GDAL (GeoTIFF and every raster format GDAL reads) as
// height grids, and the NODATA policy every grid reader shares: a NODATA
// cell is never free space by accident.
#pragma once

#include <string>

#include "tools/site/grid_files.hpp"
#include "tools/site/obstacles.hpp"
#include "tools/site/site_frame.hpp"

namespace tools::site {

// What to do with NODATA cells (and NaN heights) of a grid.
struct NodataPolicy {
  enum class Mode { kRefuse, kHighest, kValue };
  Mode mode = Mode::kRefuse;
  double value_m = 0;  // kValue: the height NODATA cells get, in the file's (local) frame
};

struct RasterRequest {
  int band = 1;         // 1-based, as GDAL counts
  bool survey = false;  // the file's coordinates are survey coordinates: shift by the site frame
  const SiteFrame* frame = nullptr;
  double max_bytes = kUnlimitedBytes;
};

// Reads band `band` of a north-up raster with square pixels. Samples sit at
// pixel centres. NODATA cells and NaN heights come back as NaN (for
// ApplyNodata). Refuses, naming the file and the place (header, band, row):
// what GDAL cannot open or read, a rotated or non-square geotransform, sizes
// outside [2, 100000] or over the memory budget, a CRS that is not the
// site's or not metric, coordinates or heights beyond ±kMaxDataCoordM once
// in the local frame. `crs_found` says which CRS the file had.
HeightGrid LoadRasterGrid(const std::string& path, const RasterRequest& request, std::string* crs_found = nullptr);

// Replaces NaN samples as the policy says (or refuses, naming the first
// cell); returns what was done, for the load notes ("" when nothing was
// missing).
std::string ApplyNodata(HeightGrid& grid, const NodataPolicy& policy, const std::string& path);

}  // namespace tools::site
