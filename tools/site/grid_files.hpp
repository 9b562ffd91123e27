// Readers for the site's data files: ESRI ASCII grids (.asc) for terrain and
// heightfields, XYZ text (.xyz) for laser-scanner point clouds. Errors name
// the file and line, what was expected and what was found.
#pragma once

#include <string>
#include <vector>

#include "tools/common/vec3.hpp"
#include "tools/site/obstacles.hpp"

namespace tools::site {

// Header: ncols, nrows, xllcorner|xllcenter, yllcorner|yllcenter, cellsize,
// optional NODATA_value (any order, keys case-insensitive); then nrows rows
// of ncols heights, north row first. NODATA cells are rejected. Samples sit
// at cell centres: a corner origin is shifted by half a cell.
HeightGrid LoadAscGrid(const std::string& path);
HeightGrid ParseAscGrid(const std::string& text, const std::string& path_for_errors);

// One point a line: "x y z" (spaces, tabs or commas); further columns
// (intensity, colour) are ignored; blank lines and lines starting with '#'
// or '//' are skipped.
std::vector<Vec3> LoadXyzPoints(const std::string& path);
std::vector<Vec3> ParseXyzPoints(const std::string& text, const std::string& path_for_errors);

}  // namespace tools::site
