// Readers for the site's data files: ESRI ASCII grids (.asc) for terrain and
// heightfields, XYZ text (.xyz) for laser-scanner point clouds. Errors name
// the file and line, what was expected and what was found.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "tools/common/vec3.hpp"
#include "tools/site/obstacles.hpp"

namespace tools::site {

// Data-file contents are bounded like the site JSON's numbers: every
// coordinate and height, in metres, within ±kMaxDataCoordM of the world
// origin (the map itself lies within ±2000 m), so all later arithmetic is
// finite and exact enough.
inline constexpr double kMaxDataCoordM = 10000;

// Working memory one sample, point or triangle costs once loaded (the values,
// the obstacle's triangles and search tree); data files count against the
// tool's memory budget with these.
inline constexpr double kAscBytesPerSample = 200;
inline constexpr double kXyzBytesPerPoint = 100;
inline constexpr double kStlBytesPerTriangle = 300;

inline constexpr double kUnlimitedBytes = std::numeric_limits<double>::infinity();

// "2.0 MB", "3.41 GB": for memory messages.
std::string FormatBytes(double bytes);

// Header: ncols, nrows, xllcorner|xllcenter, yllcorner|yllcenter, cellsize,
// optional NODATA_value (any order, keys case-insensitive); then nrows rows
// of ncols heights, north row first. NODATA cells are rejected. Samples sit
// at cell centres: a corner origin is shifted by half a cell. Before any
// memory is reserved, ncols x nrows is checked against the bytes the file
// holds and, at kAscBytesPerSample, against max_bytes.
//
// With options: coordinates and heights are first shifted by
// survey_origin_m (a file in survey coordinates, into the site frame, in
// double precision), and with keep_nodata NODATA samples come back as NaN
// for the caller's NODATA policy (raster_files.hpp) instead of an error.
struct GridReadOptions {
  Vec3 survey_origin_m{};
  bool keep_nodata = false;
};
HeightGrid LoadAscGrid(const std::string& path, double max_bytes = kUnlimitedBytes,
                       const GridReadOptions& options = {});
HeightGrid ParseAscGrid(const std::string& text, const std::string& path_for_errors, double max_bytes = kUnlimitedBytes,
                        const GridReadOptions& options = {});

// One point a line: "x y z" (spaces, tabs or commas); further columns
// (intensity, colour) are ignored; blank lines and lines starting with '#'
// or '//' are skipped. Coordinates are multiplied by `scale` (file units to
// metres) and must then lie within ±kMaxDataCoordM; the points may take at
// most max_bytes at kXyzBytesPerPoint.
// survey_origin_m is subtracted (after the scale) before the bound applies.
std::vector<Vec3> LoadXyzPoints(const std::string& path, double scale = 1.0, double max_bytes = kUnlimitedBytes,
                                const Vec3& survey_origin_m = {});
std::vector<Vec3> ParseXyzPoints(const std::string& text, const std::string& path_for_errors, double scale = 1.0,
                                 double max_bytes = kUnlimitedBytes, const Vec3& survey_origin_m = {});

}  // namespace tools::site
