// Buried pipes as CSV: one vertex a row, "run, x, y, z[, radius]"; the rows
// of one run are consecutive and make its polyline.
#pragma once

#include <string>
#include <vector>

#include "tools/site/grid_files.hpp"
#include "tools/site/obstacles.hpp"

namespace tools::site {

inline constexpr double kMinPipeRadiusM = 0.005;
inline constexpr double kMaxPipeRadiusM = 5.0;
inline constexpr double kPipeBytesPerVertex = 100;

// Separators: commas, semicolons, spaces or tabs. Blank lines and lines
// starting with '#' are skipped; a first line whose coordinates are not
// numbers is a header. A row's radius (metres) overrides default_radius_m
// (0: every row must give one) and must be the same along a run. survey_origin
// is subtracted, in double precision, before the ±kMaxDataCoordM bound.
// Errors name the file and line.
std::vector<PipeRun> ParsePipeCsv(const std::string& text, const std::string& path_for_errors, double default_radius_m,
                                  const Vec3& survey_origin_m = {}, double max_bytes = kUnlimitedBytes);
std::vector<PipeRun> LoadPipeCsv(const std::string& path, double default_radius_m, const Vec3& survey_origin_m = {},
                                 double max_bytes = kUnlimitedBytes);

}  // namespace tools::site
