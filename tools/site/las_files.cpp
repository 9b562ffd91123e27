#include "tools/site/las_files.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/site/site_frame.hpp"

namespace tools::site {
namespace {

// Header field offsets (LAS 1.4 R15, table 3; the same in 1.2 and 1.3 up to
// the point data area).
constexpr std::size_t kVersionMajor = 24, kVersionMinor = 25, kHeaderSize = 94, kOffsetToPoints = 96, kVlrCount = 100,
                      kPointFormat = 104, kRecordLength = 105, kLegacyCount = 107, kScale = 131, kOffset = 155,
                      kExtendedCount = 247;
constexpr std::size_t kVlrHeaderBytes = 54;

std::string Num(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.10g", v);
  return s;
}

// Little-endian reads, bounds-checked by the caller.
struct Bytes {
  const std::vector<std::uint8_t>& b;
  template <typename T>
  T At(std::size_t offset) const {
    T v;
    std::memcpy(&v, b.data() + offset, sizeof v);  // the format and every host we build for are little-endian
    return v;
  }
};

std::size_t MinHeaderSize(int minor) { return minor >= 4 ? 375 : minor == 3 ? 235 : 227; }

// The CRS from the VLRs: the OGC WKT record (LASF_Projection 2112), else the
// projected or geographic EPSG code in the GeoKey directory (34735).
std::string ReadCrs(const Bytes& in, std::size_t header_size, std::size_t vlr_count, std::size_t points_at,
                    const std::string& path) {
  std::size_t at = header_size;
  std::string wkt, epsg;
  for (std::size_t i = 0; i < vlr_count; ++i) {
    if (at + kVlrHeaderBytes > points_at) {
      throw ToolError(path, "VLR " + std::to_string(i) + " (byte offset " + std::to_string(at) + ")",
                      "the variable length record runs past the offset to the points (" + std::to_string(points_at) +
                          "); the header's VLR count (" + std::to_string(vlr_count) + ") is wrong or the file is cut");
    }
    const std::string user(reinterpret_cast<const char*>(in.b.data() + at + 2),
                           strnlen(reinterpret_cast<const char*>(in.b.data() + at + 2), 16));
    const auto record = in.At<std::uint16_t>(at + 18);
    const std::size_t length = in.At<std::uint16_t>(at + 20);
    const std::size_t body = at + kVlrHeaderBytes;
    if (body + length > points_at) {
      throw ToolError(path, "VLR " + std::to_string(i) + " (byte offset " + std::to_string(at) + ")",
                      "its " + std::to_string(length) + " bytes run past the offset to the points");
    }
    if (user == "LASF_Projection" && record == 2112 && length > 0) {
      wkt.assign(reinterpret_cast<const char*>(in.b.data() + body),
                 strnlen(reinterpret_cast<const char*>(in.b.data() + body), length));
    }
    if (user == "LASF_Projection" && record == 34735 && length >= 8) {
      const std::size_t keys = in.At<std::uint16_t>(body + 6);
      for (std::size_t k = 0; k < keys && body + 8 + 8 * k + 8 <= body + length; ++k) {
        const std::size_t e = body + 8 + 8 * k;
        const auto id = in.At<std::uint16_t>(e), location = in.At<std::uint16_t>(e + 2),
                   value = in.At<std::uint16_t>(e + 6);
        // ProjectedCSTypeGeoKey (3072) first, GeographicTypeGeoKey (2048) otherwise.
        if (location == 0 && (id == 3072 || (id == 2048 && epsg.empty())) && value > 0 && value < 32767) {
          epsg = "EPSG:" + std::to_string(value);
        }
      }
    }
    at = body + length;
  }
  return wkt.empty() ? epsg : wkt;
}

struct LasHeader {
  int minor = 0, format = 0;
  std::size_t header_size = 0, points_at = 0, record = 0, count = 0;
  double scale[3] = {1, 1, 1}, offset[3] = {0, 0, 0};
};

void ReadCountAndScales(const Bytes& in, const std::string& path, double max_bytes, LasHeader& h);

// Signature, version, sizes, offsets and the point format.
LasHeader ReadHeader(const Bytes& in, const std::string& path, double max_bytes) {
  const std::size_t size = in.b.size();
  if (size < 4 || std::memcmp(in.b.data(), "LASF", 4) != 0) {
    throw ToolError(path, "byte offset 0", "expected the LAS signature \"LASF\"; this is not a LAS file");
  }
  if (size < 227)
    throw ToolError(path, "header", "truncated: " + std::to_string(size) + " bytes, a LAS header takes at least 227");
  LasHeader h;
  const int major = in.At<std::uint8_t>(kVersionMajor);
  h.minor = in.At<std::uint8_t>(kVersionMinor);
  if (major != 1 || h.minor < 2 || h.minor > 4) {
    throw ToolError(path, "header (version, byte offset 24)",
                    "LAS version " + std::to_string(major) + "." + std::to_string(h.minor) +
                        "; expected 1.2, 1.3 or 1.4 (convert older files with pdal translate)");
  }
  h.header_size = in.At<std::uint16_t>(kHeaderSize);
  h.points_at = in.At<std::uint32_t>(kOffsetToPoints);
  const int raw_format = in.At<std::uint8_t>(kPointFormat);
  h.record = in.At<std::uint16_t>(kRecordLength);
  if (raw_format & 0xC0) {
    throw ToolError(path, "header (point format, byte offset 104)",
                    "the points are LAZ-compressed; LAZ is not read: decompress it first (laszip -i in.laz -o "
                    "out.las, or pdal translate in.laz out.las)");
  }
  h.format = raw_format;
  if (h.header_size < MinHeaderSize(h.minor) || h.header_size > size) {
    throw ToolError(path, "header (header size, byte offset 94)",
                    "header size " + std::to_string(h.header_size) + "; LAS 1." + std::to_string(h.minor) +
                        " needs at least " + std::to_string(MinHeaderSize(h.minor)) + " and the file has " +
                        std::to_string(size) + " bytes");
  }
  if (h.points_at < h.header_size || h.points_at > size) {
    throw ToolError(path, "header (offset to point data, byte offset 96)",
                    "offset " + std::to_string(h.points_at) + " is before the end of the header (" +
                        std::to_string(h.header_size) + ") or past the end of the file (" + std::to_string(size) + ")");
  }
  if (h.format > 10 || (h.format >= 6 && h.minor < 4) || ((h.format == 4 || h.format == 5) && h.minor < 3)) {
    throw ToolError(path, "header (point format, byte offset 104)",
                    "point format " + std::to_string(h.format) + " in LAS 1." + std::to_string(h.minor) +
                        "; expected 0-3 (1.2), 0-5 (1.3) or 0-10 (1.4)");
  }
  if (h.record < static_cast<std::size_t>(LasMinRecordLength(h.format))) {
    throw ToolError(path, "header (point record length, byte offset 105)",
                    std::to_string(h.record) + " bytes; point format " + std::to_string(h.format) + " needs at least " +
                        std::to_string(LasMinRecordLength(h.format)));
  }
  ReadCountAndScales(in, path, max_bytes, h);
  return h;
}

// The point count (against the file and the budget), scales and offsets.
void ReadCountAndScales(const Bytes& in, const std::string& path, double max_bytes, LasHeader& h) {
  const std::uint64_t legacy = in.At<std::uint32_t>(kLegacyCount);
  std::uint64_t count = legacy;
  if (h.minor >= 4) {
    const auto extended = in.At<std::uint64_t>(kExtendedCount);
    if (legacy != 0 && legacy != extended) {
      throw ToolError(path, "header (point counts, byte offsets 107 and 247)",
                      "the legacy point count " + std::to_string(legacy) + " disagrees with the 64-bit count " +
                          std::to_string(extended));
    }
    count = extended;
  }
  const std::uint64_t room = (in.b.size() - h.points_at) / h.record;
  if (count > room) {
    throw ToolError(path, "header (point count)",
                    "truncated: the header says " + std::to_string(count) + " points of " + std::to_string(h.record) +
                        " bytes, the file holds " + std::to_string(room) + " after byte " +
                        std::to_string(h.points_at));
  }
  if (count == 0) throw ToolError(path, "header (point count)", "no points");
  h.count = static_cast<std::size_t>(count);
  const double memory = kXyzBytesPerPoint * static_cast<double>(h.count);
  if (memory > max_bytes) {
    throw ToolError(path, "header (point count)",
                    std::to_string(h.count) + " points need about " + FormatBytes(memory) +
                        " of working memory, over what is left of the memory budget (" + FormatBytes(max_bytes) +
                        "); thin the cloud (e.g. pdal translate with filters.voxelcenternearestneighbor) or raise "
                        "--memory-budget");
  }
  for (int a = 0; a < 3; ++a) {
    h.scale[a] = in.At<double>(kScale + 8 * static_cast<std::size_t>(a));
    h.offset[a] = in.At<double>(kOffset + 8 * static_cast<std::size_t>(a));
    if (!(h.scale[a] > 0 && h.scale[a] <= 1e3)) {
      throw ToolError(path, std::string("header (") + "xyz"[a] + " scale factor)",
                      Num(h.scale[a]) + "; expected a positive number up to 1000");
    }
    if (!(std::fabs(h.offset[a]) <= kMaxSurveyCoordM)) {
      throw ToolError(path, std::string("header (") + "xyz"[a] + " offset)",
                      Num(h.offset[a]) + "; expected within ±" + Num(kMaxSurveyCoordM) + " m");
    }
  }
}

}  // namespace

int LasMinRecordLength(int f) {
  static constexpr int kLength[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
  return f >= 0 && f <= 10 ? kLength[f] : 0;
}

LasCloud ParseLas(const std::vector<std::uint8_t>& bytes, const std::string& path, double max_bytes,
                  const Vec3& origin) {
  const Bytes in{bytes};
  const LasHeader h = ReadHeader(in, path, max_bytes);
  LasCloud cloud;
  cloud.version_minor = h.minor;
  cloud.point_format = h.format;
  cloud.crs = ReadCrs(in, h.header_size, in.At<std::uint32_t>(kVlrCount), h.points_at, path);
  const double o[3] = {origin.x, origin.y, origin.z};
  cloud.points.reserve(h.count);
  for (std::size_t i = 0; i < h.count; ++i) {
    const std::size_t at = h.points_at + i * h.record;
    double v[3];
    for (int a = 0; a < 3; ++a) {
      const auto raw = in.At<std::int32_t>(at + 4 * static_cast<std::size_t>(a));
      v[a] = static_cast<double>(raw) * h.scale[a] + h.offset[a] - o[a];  // double precision throughout
      if (!(std::fabs(v[a]) <= kMaxDataCoordM)) {
        throw ToolError(path, "point " + std::to_string(i) + " (byte offset " + std::to_string(at) + ")",
                        std::string("coordinate ") + "xyz"[a] + " = " + Num(v[a]) +
                            " m in the local frame is out of range: expected within ±" + Num(kMaxDataCoordM) +
                            " m (is the site frame's origin right?)");
      }
    }
    cloud.points.push_back({v[0], v[1], v[2]});
  }
  return cloud;
}

LasCloud LoadLas(const std::string& path, double max_bytes, const Vec3& origin) {
  return ParseLas(ReadBinaryFile(path), path, max_bytes, origin);
}

}  // namespace tools::site
