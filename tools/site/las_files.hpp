// LAS 1.2 to 1.4 laser scans (point formats 0 to 10), read by our own
// careful reader: no LAS library is packaged in Debian. LAZ (compressed
// LAS) is refused with what to do instead.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tools/common/vec3.hpp"
#include "tools/site/grid_files.hpp"

namespace tools::site {

struct LasCloud {
  std::vector<Vec3> points;  // in the local frame (survey origin subtracted)
  int version_minor = 0;     // 2, 3 or 4
  int point_format = 0;      // 0 to 10
  std::string crs;           // "EPSG:n" from the GeoKeys, or the OGC WKT record; empty: none
};

// The point record length each format needs at least (LAS 1.4 R15 table).
int LasMinRecordLength(int point_format);

// Every header field the reader relies on is checked against the version
// and the file's size: signature "LASF", version 1.2-1.4, header size, the
// offset to the points, the VLRs (walked, to find the CRS), the point format
// and record length, the point count (the 64-bit one in 1.4, which must
// agree with the legacy one when both are set), scales (> 0) and offsets.
// Coordinates are X * scale + offset - survey_origin, in double precision,
// then bounded to ±kMaxDataCoordM. Errors name the file and the header field
// or the point (index and byte offset).
LasCloud ParseLas(const std::vector<std::uint8_t>& bytes, const std::string& path_for_errors,
                  double max_bytes = kUnlimitedBytes, const Vec3& survey_origin_m = {});
LasCloud LoadLas(const std::string& path, double max_bytes = kUnlimitedBytes, const Vec3& survey_origin_m = {});

}  // namespace tools::site
