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

HeightGrid ParseAscGrid(const std::string& text, const std::string& path, double max_bytes) {
  Tokenizer tok{text};
  std::string_view line;
  std::size_t size_line = 0;  // the later of the ncols / nrows lines
  std::size_t x_line = 0, y_line = 0, cell_line = 0;
  std::size_t data_start = text.size();  // byte offset of the first data line
  double ncols = -1, nrows = -1, xll = NAN, yll = NAN, cell = -1, nodata = NAN;
  bool x_corner = true, y_corner = true, have_nodata = false;
  bool have_x = false, have_y = false;
  std::vector<std::string_view> pending;  // first data line's tokens
  std::size_t pending_line = 0;
  std::size_t line_start = tok.pos;
  while (tok.NextLine(line)) {
    const auto parts = Split(line, false);
    if (parts.empty()) {
      line_start = tok.pos;
      continue;
    }
    if (!std::isalpha(static_cast<unsigned char>(parts[0][0]))) {
      pending = parts;
      pending_line = tok.line;
      data_start = line_start;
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
    if (key == "ncols") {
      ncols = v;
      size_line = tok.line;
    } else if (key == "nrows") {
      nrows = v;
      size_line = tok.line;
    } else if (key == "xllcorner" || key == "xllcenter") {
      xll = v;
      have_x = true;
      x_corner = key == "xllcorner";
      x_line = tok.line;
    } else if (key == "yllcorner" || key == "yllcenter") {
      yll = v;
      have_y = true;
      y_corner = key == "yllcorner";
      y_line = tok.line;
    } else if (key == "cellsize") {
      cell = v;
      cell_line = tok.line;
    } else if (key == "nodata_value") {
      nodata = v;
      have_nodata = true;
    } else {
      throw ToolError(path, Line(tok.line),
                      "unknown ESRI ASCII grid header key \"" + std::string(parts[0]) +
                          "\"; expected ncols, nrows, xllcorner|xllcenter, yllcorner|yllcenter, cellsize, "
                          "NODATA_value");
    }
  }
  auto require = [&](bool ok, const char* what) {
    if (!ok) throw ToolError(path, "header", std::string("missing or invalid ") + what);
  };
  require(ncols >= 2 && ncols <= 100000 && ncols == std::floor(ncols), "ncols (an integer in [2, 100000])");
  require(nrows >= 2 && nrows <= 100000 && nrows == std::floor(nrows), "nrows (an integer in [2, 100000])");
  require(have_x, "xllcorner or xllcenter");
  require(have_y, "yllcorner or yllcenter");
  require(cell > 0 && cell <= 1e4, "cellsize (a number in (0, 10000])");
  HeightGrid g;
  g.cols = static_cast<std::size_t>(ncols);
  g.rows = static_cast<std::size_t>(nrows);
  g.cell = cell;
  g.x0 = x_corner ? xll + cell / 2 : xll;
  g.y0 = y_corner ? yll + cell / 2 : yll;
  const std::size_t expected = g.cols * g.rows;
  // Check what the header asks for against what the file can hold and
  // against the memory budget before reserving anything: every value
  // takes at least a digit and a separator.
  const std::size_t have_bytes = text.size() - data_start;
  const std::size_t can_hold = (have_bytes + 1) / 2;
  if (can_hold < expected) {
    throw ToolError(path, Line(size_line),
                    "truncated grid: expected ncols x nrows = " + std::to_string(g.cols) + " x " +
                        std::to_string(g.rows) + " = " + std::to_string(expected) + " values, but the " +
                        std::to_string(have_bytes) + " bytes after the header hold at most " +
                        std::to_string(can_hold) + "; check ncols and nrows");
  }
  // The grid's footprint, in metres, must lie within the data bound.
  auto footprint = [&](double lo, std::size_t n, std::size_t at, const char* axis) {
    const double hi = lo + static_cast<double>(n - 1) * cell;
    if (!(std::fabs(lo) <= kMaxDataCoordM && std::fabs(hi) <= kMaxDataCoordM)) {
      throw ToolError(path, Line(at),
                      std::string("the grid's samples span ") + axis + " = " + Num(lo) + " to " + Num(hi) +
                          " m; expected within ±" + Num(kMaxDataCoordM) + " m of the world origin");
    }
  };
  footprint(g.x0, g.cols, std::max(x_line, cell_line), "x");
  footprint(g.y0, g.rows, std::max(y_line, cell_line), "y");
  const double memory = kAscBytesPerSample * static_cast<double>(expected);
  if (memory > max_bytes) {
    throw ToolError(path, Line(size_line),
                    "ncols x nrows = " + std::to_string(expected) + " samples need about " + FormatBytes(memory) +
                        " of working memory, over what is left of the memory budget (" + FormatBytes(max_bytes) +
                        "); resample the grid to a coarser cellsize or crop it, or raise --memory-budget");
  }
  g.heights.reserve(expected);
  auto take = [&](const std::vector<std::string_view>& parts, std::size_t line_no) {
    for (const auto& t : parts) {
      double v = 0;
      if (!ParseDouble(t, v)) throw ToolError(path, Line(line_no), "expected a height, found " + Shown(t));
      if (have_nodata && v == nodata) {
        throw ToolError(path, Line(line_no),
                        "NODATA value " + std::string(t) + " at sample " + std::to_string(g.heights.size()) + " (row " +
                            std::to_string(g.heights.size() / g.cols) + " from the north); fill the grid");
      }
      if (g.heights.size() == expected) {
        throw ToolError(path, Line(line_no), "more than ncols x nrows = " + std::to_string(expected) + " values");
      }
      if (!(std::fabs(v) <= kMaxDataCoordM)) {
        throw ToolError(path, Line(line_no),
                        "height " + Shown(t) + " at sample " + std::to_string(g.heights.size()) +
                            " is out of range: expected within ±" + Num(kMaxDataCoordM) + " m");
      }
      g.heights.push_back(v);
    }
  };
  if (pending_line != 0) take(pending, pending_line);
  while (tok.NextLine(line)) take(Split(line, false), tok.line);
  if (g.heights.size() != expected) {
    throw ToolError(path, Line(tok.line),
                    "truncated grid: expected ncols x nrows = " + std::to_string(expected) + " values, found " +
                        std::to_string(g.heights.size()));
  }
  return g;
}

HeightGrid LoadAscGrid(const std::string& path, double max_bytes) {
  return ParseAscGrid(ReadTextFile(path), path, max_bytes);
}

std::vector<Vec3> ParseXyzPoints(const std::string& text, const std::string& path, double scale, double max_bytes) {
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
    for (int i = 0; i < 3; ++i) {
      v[i] *= scale;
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

std::vector<Vec3> LoadXyzPoints(const std::string& path, double scale, double max_bytes) {
  return ParseXyzPoints(ReadTextFile(path), path, scale, max_bytes);
}

}  // namespace tools::site
