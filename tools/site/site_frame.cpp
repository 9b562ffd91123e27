#include "tools/site/site_frame.hpp"

#include <cpl_error.h>
#include <ogr_spatialref.h>

#include <cmath>

#include "tools/common/tool_error.hpp"

namespace tools::site {
namespace {

// Reads a CRS from user text without touching files or the network.
bool ReadCrs(const std::string& text, OGRSpatialReference& srs) {
  const char* const options[] = {"ALLOW_NETWORK_ACCESS=NO", "ALLOW_FILE_ACCESS=NO", nullptr};
  CPLPushErrorHandler(CPLQuietErrorHandler);  // PROJ's complaints become our error, not stderr noise
  const bool ok = srs.SetFromUserInput(text.c_str(), options) == OGRERR_NONE;
  CPLPopErrorHandler();
  return ok;
}

std::string NameOf(const OGRSpatialReference& srs) {
  const char* name = srs.GetName();
  std::string s = name ? name : "unnamed CRS";
  const char* auth = srs.GetAuthorityName(nullptr);
  const char* code = srs.GetAuthorityCode(nullptr);
  if (auth && code) s += std::string(" (") + auth + ":" + code + ")";
  return s;
}

}  // namespace

std::string CrsName(const std::string& text, const std::string& file, const std::string& where) {
  OGRSpatialReference srs;
  if (!ReadCrs(text, srs)) {
    throw ToolError(
        file, where,
        "cannot read the coordinate reference system \"" + text.substr(0, 80) + "\"; expected \"EPSG:<code>\" or WKT");
  }
  return NameOf(srs);
}

std::string RequireSiteCrs(const SiteFrame& frame, const std::string& file_crs, const std::string& file,
                           const std::string& where) {
  if (file_crs.empty()) return "none given (taken to be the site's)";
  OGRSpatialReference theirs;
  if (!ReadCrs(file_crs, theirs)) {
    throw ToolError(file, where, "the file's coordinate reference system cannot be read");
  }
  if (frame.crs.empty()) return NameOf(theirs);
  OGRSpatialReference ours;
  if (!ReadCrs(frame.crs, ours)) throw ToolError(file, where, "the site's CRS cannot be read");
  const char* const criteria[] = {"CRITERION=EQUIVALENT_EXCEPT_AXIS_ORDER_GEOGCRS", nullptr};
  if (!ours.IsSame(&theirs, criteria)) {
    throw ToolError(file, where,
                    "its coordinate reference system is " + NameOf(theirs) + ", the site's (site_frame.crs) is " +
                        NameOf(ours) + "; reproject the file (e.g. gdalwarp -t_srs, pdal translate) or fix site_frame");
  }
  return NameOf(theirs);
}

void RequireMetricCrs(const std::string& file_crs, const std::string& file, const std::string& where) {
  if (file_crs.empty()) return;
  OGRSpatialReference srs;
  if (!ReadCrs(file_crs, srs)) throw ToolError(file, where, "the file's coordinate reference system cannot be read");
  if (!srs.IsProjected()) {
    throw ToolError(file, where,
                    "its CRS " + NameOf(srs) +
                        " is not projected (degrees, not metres); reproject it to the site's "
                        "projected CRS");
  }
  const double unit = srs.GetLinearUnits(nullptr);
  if (!(std::fabs(unit - 1.0) < 1e-12)) {
    throw ToolError(file, where,
                    "its CRS " + NameOf(srs) + " measures in units of " + std::to_string(unit) +
                        " m, not metres; reproject it to a metric CRS");
  }
}

}  // namespace tools::site
