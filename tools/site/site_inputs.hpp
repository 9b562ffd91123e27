// The site loader's readers for survey data (site_loader.cpp): the site
// frame, rasters through GDAL, LAS scans, LandXML design surfaces and pipes.
// Not part of the site API.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tools/common/json_reader.hpp"
#include "tools/site/obstacles.hpp"
#include "tools/site/site_frame.hpp"

namespace tools::site::detail {

struct InputContext {
  const SiteFrame& frame;
  double max_bytes;                 // what is left of the memory budget
  std::vector<std::string>& notes;  // what was done with imperfect data
  double bytes_used = 0;            // the working memory the file's contents take once loaded
};

SiteFrame ReadSiteFrame(const JsonReader& r);

// The survey origin to subtract from a file's coordinates: the site frame's
// when the file is in survey coordinates (key "frame", default "survey" when
// the site has a frame), else zero.
Vec3 SurveyOrigin(const JsonReader& r, const SiteFrame& frame);

// A height grid: an ESRI ASCII grid (.asc, our own reader) or any raster
// GDAL reads (keys "band", "nodata", "frame"), NODATA handled as "nodata"
// says.
HeightGrid ReadSurfaceGrid(const JsonReader& r, const std::string& file, InputContext& ctx);

// Points of a scan: XYZ text, or LAS (.las); LAZ is refused.
std::vector<Vec3> ReadScanPoints(const JsonReader& r, const std::string& file, double scale, InputContext& ctx);

std::unique_ptr<Obstacle> ReadDesignSurface(const JsonReader& r, const std::string& file, InputContext& ctx);

// `points` and `radius` in the site JSON, or a CSV file (empty file: none).
std::unique_ptr<Obstacle> ReadPipe(const JsonReader& r, const std::string& file, InputContext& ctx);

}  // namespace tools::site::detail
