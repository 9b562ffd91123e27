// The site frame: where the map's local origin lies in survey coordinates
// (projected eastings and northings in the millions of metres) and,
// optionally, the survey's coordinate reference system. Data files in survey
// coordinates are shifted into the local frame, in double precision, before
// anything else is done with them; a file whose CRS is not the site's is
// refused. CRS texts are read by GDAL/PROJ (OGRSpatialReference).
#pragma once

#include <string>

#include "tools/common/vec3.hpp"

namespace tools::site {

// The survey origin may be anywhere a projected CRS puts a site (UTM
// northings reach 10,000 km); the map itself stays within ±2000 m of it.
inline constexpr double kMaxSurveyCoordM = 2.0e7;

struct SiteFrame {
  bool given = false;
  Vec3 origin_m;         // the local origin in survey coordinates
  std::string crs;       // as the user wrote it ("EPSG:32633" or WKT); empty: not given
  std::string crs_name;  // its name as PROJ knows it, for messages

  // Survey coordinates -> local (double precision throughout).
  Vec3 ToLocal(const Vec3& survey) const { return survey - origin_m; }
};

// The CRS's name, or a ToolError at file/where when GDAL/PROJ cannot read
// the text (no file or network access: the text is hostile input).
std::string CrsName(const std::string& crs_text, const std::string& file, const std::string& where);

// Throws a ToolError at file/where when the site has a CRS and the file's
// (WKT, "EPSG:n", as GDAL reports it; empty when the file has none) is a
// different one. Returns what was found, for the load notes.
std::string RequireSiteCrs(const SiteFrame& frame, const std::string& file_crs, const std::string& file,
                           const std::string& where);

// Throws a ToolError at file/where unless the CRS's linear unit is the metre
// (a CRS in feet would need every coordinate converted).
void RequireMetricCrs(const std::string& file_crs, const std::string& file, const std::string& where);

}  // namespace tools::site
