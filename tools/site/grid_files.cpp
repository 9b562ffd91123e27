#include "tools/site/grid_files.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"

namespace tools::site {
namespace {

std::string Line(std::size_t n) { return "line " + std::to_string(n); }

std::string Shown(std::string_view token) {
  std::string s(token.substr(0, 40));
  return "\"" + s + (token.size() > 40 ? "...\"" : "\"");
}

// Strict number parse of a whole token (no trailing garbage, finite).
bool ParseDouble(std::string_view token, double& out) {
  if (token.empty()) return false;
  const char* begin = token.data();
  if (*begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, token.data() + token.size(), out);
  return ec == std::errc() && ptr == token.data() + token.size() && std::isfinite(out);
}

// Splits text into lines and whitespace/comma separated tokens.
struct Tokenizer {
  std::string_view text;
  std::size_t pos = 0;
  std::size_t line = 0;

  bool NextLine(std::string_view& out) {
    if (pos >= text.size()) return false;
    const std::size_t end = text.find('\n', pos);
    out = text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    pos = end == std::string_view::npos ? text.size() : end + 1;
    ++line;
    if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
    return true;
  }
};

std::vector<std::string_view> Split(std::string_view line, bool commas) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  auto sep = [commas](char c) { return std::isspace(static_cast<unsigned char>(c)) || (commas && c == ','); };
  while (i < line.size()) {
    while (i < line.size() && sep(line[i])) ++i;
    std::size_t j = i;
    while (j < line.size() && !sep(line[j])) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string Num(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.10g", v);
  return s;
}

std::string Lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

}  // namespace

std::string FormatBytes(double bytes) {
  char s[32];
  if (bytes >= 1e9) {
    std::snprintf(s, sizeof s, "%.2f GB", bytes / 1e9);
  } else {
    std::snprintf(s, sizeof s, "%.1f MB", bytes / 1e6);
  }
  return s;
}

namespace {

// What the header of an ESRI ASCII grid says, with the lines that said it
// (for the messages), up to its first data line.
struct AscHeader {
  double ncols = -1, nrows = -1, xll = NAN, yll = NAN, cell = -1, nodata = NAN;
  bool x_corner = true, y_corner = true, have_nodata = false;
  bool have_x = false, have_y = false;
  std::size_t size_line = 0;  // the later of the ncols / nrows lines
  std::size_t x_line = 0, y_line = 0, cell_line = 0;
  std::size_t data_start = 0;             // byte offset of the first data line
  std::vector<std::string_view> pending;  // first data line's tokens
  std::size_t pending_line = 0;
};

// Stores the value of one "key value" header line.
void SetHeaderKey(AscHeader& h, std::string_view raw_key, const std::string& key, double v, std::size_t line,
                  const std::string& path) {
  if (key == "ncols") {
    h.ncols = v;
    h.size_line = line;
  } else if (key == "nrows") {
    h.nrows = v;
    h.size_line = line;
  } else if (key == "xllcorner" || key == "xllcenter") {
    h.xll = v;
    h.have_x = true;
    h.x_corner = key == "xllcorner";
    h.x_line = line;
  } else if (key == "yllcorner" || key == "yllcenter") {
    h.yll = v;
    h.have_y = true;
    h.y_corner = key == "yllcorner";
    h.y_line = line;
  } else if (key == "cellsize") {
    h.cell = v;
    h.cell_line = line;
  } else if (key == "nodata_value") {
    h.nodata = v;
    h.have_nodata = true;
  } else {
    throw ToolError(path, Line(line),
                    "unknown ESRI ASCII grid header key \"" + std::string(raw_key) +
                        "\"; expected ncols, nrows, xllcorner|xllcenter, yllcorner|yllcenter, cellsize, "
                        "NODATA_value");
  }
}

// Reads the header lines; stops after the first data line (a line that does
// not start with a letter), which it keeps in pending.
AscHeader ReadAscHeader(Tokenizer& tok, const std::string& path) {
  AscHeader h;
  h.data_start = tok.text.size();
  std::string_view line;
  std::size_t line_start = tok.pos;
  while (tok.NextLine(line)) {
    const auto parts = Split(line, false);
    if (parts.empty()) {
      line_start = tok.pos;
      continue;
    }
    if (!std::isalpha(static_cast<unsigned char>(parts[0][0]))) {
      h.pending = parts;
      h.pending_line = tok.line;
      h.data_start = line_start;
      break;
    }
    line_start = tok.pos;
    const std::string key = Lower(parts[0]);
    if (parts.size() != 2) {
      throw ToolError(path, Line(tok.line), "expected \"" + key + " <number>\", found " + Shown(line));
    }
    double v = 0;
    if (!ParseDouble(parts[1], v)) {
      throw ToolError(path, Line(tok.line), "expected a number after " + key + ", found " + Shown(parts[1]));
    }
    SetHeaderKey(h, parts[0], key, v, tok.line, path);
  }
  return h;
}

// The grid the header describes, without its heights; refuses a header
// that lacks a key or has one out of range.
HeightGrid GridFromHeader(const AscHeader& h, const std::string& path) {
  auto require = [&](bool ok, const char* what) {
    if (!ok) throw ToolError(path, "header", std::string("missing or invalid ") + what);
  };
  require(h.ncols >= 2 && h.ncols <= 100000 && h.ncols == std::floor(h.ncols), "ncols (an integer in [2, 100000])");
  require(h.nrows >= 2 && h.nrows <= 100000 && h.nrows == std::floor(h.nrows), "nrows (an integer in [2, 100000])");
  require(h.have_x, "xllcorner or xllcenter");
  require(h.have_y, "yllcorner or yllcenter");
  require(h.cell > 0 && h.cell <= 1e4, "cellsize (a number in (0, 10000])");
  HeightGrid g;
  g.cols = static_cast<std::size_t>(h.ncols);
  g.rows = static_cast<std::size_t>(h.nrows);
  g.cell = h.cell;
  g.x0 = h.x_corner ? h.xll + h.cell / 2 : h.xll;
  g.y0 = h.y_corner ? h.yll + h.cell / 2 : h.yll;
  return g;
}

// Checks what the header asks for against what the file can hold, against
// the data bound and against the memory budget before reserving anything.
void CheckAscSize(const AscHeader& h, const HeightGrid& g, std::size_t text_bytes, const std::string& path,
                  double max_bytes) {
  const std::size_t expected = g.cols * g.rows;
  // Every value takes at least a digit and a separator.
  const std::size_t have_bytes = text_bytes - h.data_start;
  const std::size_t can_hold = (have_bytes + 1) / 2;
  if (can_hold < expected) {
    throw ToolError(path, Line(h.size_line),
                    "truncated grid: expected ncols x nrows = " + std::to_string(g.cols) + " x " +
                        std::to_string(g.rows) + " = " + std::to_string(expected) + " values, but the " +
                        std::to_string(have_bytes) + " bytes after the header hold at most " +
                        std::to_string(can_hold) + "; check ncols and nrows");
  }
  // The grid's footprint, in metres, must lie within the data bound.
  auto footprint = [&](double lo, std::size_t n, std::size_t at, const char* axis) {
    const double hi = lo + static_cast<double>(n - 1) * g.cell;
    if (!(std::fabs(lo) <= kMaxDataCoordM && std::fabs(hi) <= kMaxDataCoordM)) {
      throw ToolError(path, Line(at),
                      std::string("the grid's samples span ") + axis + " = " + Num(lo) + " to " + Num(hi) +
                          " m; expected within ±" + Num(kMaxDataCoordM) + " m of the world origin");
    }
  };
  footprint(g.x0, g.cols, std::max(h.x_line, h.cell_line), "x");
  footprint(g.y0, g.rows, std::max(h.y_line, h.cell_line), "y");
  const double memory = kAscBytesPerSample * static_cast<double>(expected);
  if (memory > max_bytes) {
    throw ToolError(path, Line(h.size_line),
                    "ncols x nrows = " + std::to_string(expected) + " samples need about " + FormatBytes(memory) +
                        " of working memory, over what is left of the memory budget (" + FormatBytes(max_bytes) +
                        "); resample the grid to a coarser cellsize or crop it, or raise --memory-budget");
  }
}

// Appends one data line's heights to g, refusing NODATA, extra values and
// heights beyond the data bound.
void TakeHeights(const AscHeader& h, const std::vector<std::string_view>& parts, std::size_t line_no,
                 const std::string& path, const GridReadOptions& options, HeightGrid& g) {
  const std::size_t expected = g.cols * g.rows;
  for (const auto& t : parts) {
    double v = 0;
    if (!ParseDouble(t, v)) throw ToolError(path, Line(line_no), "expected a height, found " + Shown(t));
    const bool nodata = h.have_nodata && v == h.nodata;
    if (nodata && !options.keep_nodata) {
      throw ToolError(path, Line(line_no),
                      "NODATA value " + std::string(t) + " at sample " + std::to_string(g.heights.size()) + " (row " +
                          std::to_string(g.heights.size() / g.cols) + " from the north); fill the grid");
    }
    if (g.heights.size() == expected) {
      throw ToolError(path, Line(line_no), "more than ncols x nrows = " + std::to_string(expected) + " values");
    }
    if (nodata) {
      g.heights.push_back(NAN);
      continue;
    }
    v -= options.survey_origin_m.z;
    if (!(std::fabs(v) <= kMaxDataCoordM)) {
      throw ToolError(path, Line(line_no),
                      "height " + Shown(t) + " at sample " + std::to_string(g.heights.size()) +
                          " is out of range: expected within ±" + Num(kMaxDataCoordM) + " m");
    }
    g.heights.push_back(v);
  }
}

}  // namespace

HeightGrid ParseAscGrid(const std::string& text, const std::string& path, double max_bytes,
                        const GridReadOptions& options) {
  Tokenizer tok{text};
  const AscHeader h = ReadAscHeader(tok, path);
  HeightGrid g = GridFromHeader(h, path);
  g.x0 -= options.survey_origin_m.x;  // double precision, before anything else
  g.y0 -= options.survey_origin_m.y;
  CheckAscSize(h, g, text.size(), path, max_bytes);
  const std::size_t expected = g.cols * g.rows;
  g.heights.reserve(expected);
  if (h.pending_line != 0) TakeHeights(h, h.pending, h.pending_line, path, options, g);
  std::string_view line;
  while (tok.NextLine(line)) TakeHeights(h, Split(line, false), tok.line, path, options, g);
  if (g.heights.size() != expected) {
    throw ToolError(path, Line(tok.line),
                    "truncated grid: expected ncols x nrows = " + std::to_string(expected) + " values, found " +
                        std::to_string(g.heights.size()));
  }
  return g;
}

HeightGrid LoadAscGrid(const std::string& path, double max_bytes, const GridReadOptions& options) {
  return ParseAscGrid(ReadTextFile(path), path, max_bytes, options);
}

std::vector<Vec3> ParseXyzPoints(const std::string& text, const std::string& path, double scale, double max_bytes,
                                 const Vec3& survey_origin_m) {
  Tokenizer tok{text};
  std::string_view line;
  std::vector<Vec3> points;
  while (tok.NextLine(line)) {
    const auto parts = Split(line, true);
    if (parts.empty() || parts[0][0] == '#' || parts[0].substr(0, 2) == "//") continue;
    if (parts.size() < 3) {
      throw ToolError(path, Line(tok.line), "expected at least 3 numbers (x y z), found " + Shown(line));
    }
    double v[3];
    for (int i = 0; i < 3; ++i) {
      if (!ParseDouble(parts[static_cast<std::size_t>(i)], v[i])) {
        throw ToolError(
            path, Line(tok.line),
            std::string("expected a number for ") + "xyz"[i] + ", found " + Shown(parts[static_cast<std::size_t>(i)]));
      }
    }
    const double origin[3] = {survey_origin_m.x, survey_origin_m.y, survey_origin_m.z};
    for (int i = 0; i < 3; ++i) {
      v[i] = v[i] * scale - origin[i];
      if (!(std::fabs(v[i]) <= kMaxDataCoordM)) {
        throw ToolError(path, Line(tok.line),
                        std::string("coordinate ") + "xyz"[i] + " = " + Shown(parts[static_cast<std::size_t>(i)]) +
                            (scale == 1.0 ? std::string() : " (times scale " + Num(scale) + ")") +
                            " is out of range: expected within ±" + Num(kMaxDataCoordM) + " m");
      }
    }
    if (kXyzBytesPerPoint * static_cast<double>(points.size() + 1) > max_bytes) {
      throw ToolError(path, Line(tok.line),
                      "more than " + std::to_string(points.size()) + " points: they need more working memory than " +
                          "is left of the memory budget (" + FormatBytes(max_bytes) +
                          "); thin the cloud (e.g. to one point a voxel) or raise --memory-budget");
    }
    points.push_back({v[0], v[1], v[2]});
  }
  if (points.empty()) throw ToolError(path, "", "no points: expected lines of \"x y z\"");
  return points;
}

std::vector<Vec3> LoadXyzPoints(const std::string& path, double scale, double max_bytes, const Vec3& survey_origin_m) {
  return ParseXyzPoints(ReadTextFile(path), path, scale, max_bytes, survey_origin_m);
}

}  // namespace tools::site
