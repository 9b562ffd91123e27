#include "tools/site/pipe_files.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>
#include <string_view>

#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"

namespace tools::site {
namespace {

std::string Num(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.10g", v);
  return s;
}

std::vector<std::string_view> Fields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  auto sep = [](char c) { return c == ',' || c == ';' || c == ' ' || c == '\t' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && sep(line[i])) ++i;
    std::size_t j = i;
    while (j < line.size() && !sep(line[j])) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

// A number, finite or not ("nan" is a bad value, not a header).
bool LooksNumeric(std::string_view t) {
  double v = 0;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) t.remove_prefix(1);
  const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  return p == t.data() + t.size() && (ec == std::errc() || ec == std::errc::result_out_of_range);
}

bool Parse(std::string_view t, double& v) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  return ec == std::errc() && p == t.data() + t.size() && std::isfinite(v);
}

// A row's vertex in the local frame, and its radius, bounded.
Vec3 CheckedVertex(const double v[4], const Vec3& origin, const std::string& path, const std::string& where) {
  if (!(v[3] >= kMinPipeRadiusM && v[3] <= kMaxPipeRadiusM)) {
    throw ToolError(path, where,
                    "radius " + Num(v[3]) + " m; expected " + Num(kMinPipeRadiusM) + " to " + Num(kMaxPipeRadiusM) +
                        " m (give it per row or as the obstacle's radius)");
  }
  const Vec3 p = Vec3{v[0], v[1], v[2]} - origin;
  if (!(std::fabs(p.x) <= kMaxDataCoordM && std::fabs(p.y) <= kMaxDataCoordM && std::fabs(p.z) <= kMaxDataCoordM)) {
    throw ToolError(path, where,
                    "the vertex lies at (" + Num(p.x) + ", " + Num(p.y) + ", " + Num(p.z) +
                        ") m in the local frame; expected within ±" + Num(kMaxDataCoordM) + " m");
  }
  return p;
}

}  // namespace

std::vector<PipeRun> ParsePipeCsv(const std::string& text, const std::string& path, double default_radius,
                                  const Vec3& origin, double max_bytes) {
  std::vector<PipeRun> runs;
  std::string current;
  std::set<std::string> finished;
  std::size_t line_no = 0, pos = 0, vertices = 0;
  bool first = true;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++line_no;
    const auto f = Fields(line);
    if (f.empty() || f[0][0] == '#') continue;
    const std::string where = "line " + std::to_string(line_no);
    double v[4] = {0, 0, 0, default_radius};
    const bool numeric = f.size() >= 4 && Parse(f[1], v[0]) && Parse(f[2], v[1]) && Parse(f[3], v[2]);
    const bool header = f.size() >= 4 && !LooksNumeric(f[1]) && !LooksNumeric(f[2]) && !LooksNumeric(f[3]);
    if (first && header) {
      first = false;
      continue;
    }
    first = false;
    if (!numeric || f.size() > 5) {
      throw ToolError(path, where,
                      "expected \"run, x, y, z[, radius]\" with numeric x, y, z, found \"" +
                          std::string(line.substr(0, 60)) + "\"");
    }
    if (f.size() == 5 && !Parse(f[4], v[3])) throw ToolError(path, where, "expected a radius in metres");
    const Vec3 p = CheckedVertex(v, origin, path, where);
    if (kPipeBytesPerVertex * static_cast<double>(++vertices) > max_bytes) {
      throw ToolError(path, where, "too many vertices for what is left of the memory budget");
    }
    const std::string run(f[0]);
    if (runs.empty() || run != current) {
      if (!runs.empty() && runs.back().points.size() < 2) {
        throw ToolError(path, where, "run \"" + current + "\" has a single vertex; a pipe needs at least 2");
      }
      if (!runs.empty()) finished.insert(current);
      if (finished.count(run)) throw ToolError(path, where, "the rows of run \"" + run + "\" are not consecutive");
      current = run;
      runs.push_back({{}, v[3]});
    } else if (v[3] != runs.back().radius_m) {
      throw ToolError(path, where, "run \"" + run + "\" changes its radius; give each radius its own run");
    }
    runs.back().points.push_back(p);
  }
  if (runs.empty()) throw ToolError(path, "", "no pipe vertices: expected rows of \"run, x, y, z[, radius]\"");
  if (runs.back().points.size() < 2) {
    throw ToolError(path, "line " + std::to_string(line_no),
                    "run \"" + current + "\" has a single vertex; a pipe needs at least 2");
  }
  return runs;
}

std::vector<PipeRun> LoadPipeCsv(const std::string& path, double default_radius, const Vec3& origin, double max_bytes) {
  return ParsePipeCsv(ReadTextFile(path), path, default_radius, origin, max_bytes);
}

}  // namespace tools::site
