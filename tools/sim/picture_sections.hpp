// Vertical sections for the pictures: which region a point is in (stencil,
// dug stencil, other obstacle, target), the sampled fill of a section, and
// the soil profiles along a line.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "tools/common/mesh.hpp"
#include "tools/sim/picture_scene.hpp"
#include "tools/sim/soil.hpp"
#include "tools/sim/svg.hpp"
#include "tools/site/site.hpp"

namespace tools::sim::picture {

enum Cell : int { kNone = 0, kStencil, kBeyond, kOther, kTarget, kTargetDug };

// Which region a point of a section is in, with a bounding-box pre-test so
// that costly obstacles (meshes) are only asked near themselves.
class Classifier {
 public:
  // Throws ToolError for a null obstacle.
  Classifier(const site::Site& site, const SoilModel& soil);
  Cell At(const Vec3& p) const;

 private:
  // Between the final and the initial ground: removed soil.
  bool Dug(const Vec3& p) const;

  const site::Site& site_;
  const SoilModel& soil_;
  std::vector<const site::Obstacle*> obstacles_;  // the utilities too
  std::vector<mesh::Aabb> bounds_;
};

// The fill attribute of a region.
std::string CellFill(Cell c);

// Fills the frame's window of a vertical section (points at(u, z)) with the
// classified regions, one rectangle per run of equal cells in a row.
template <typename At>
void DrawSectionFill(svg::Document& doc, const svg::Frame& f, const Classifier& cls, const At& at, double step) {
  const svg::Range u = f.XRange(), z = f.YRange();
  if (!(step > 0)) step = std::max(u.Span(), z.Span()) / 300.0;
  const auto nu = static_cast<std::size_t>(std::clamp(std::ceil(u.Span() / step), 1.0, 2000.0));
  const auto nz = static_cast<std::size_t>(std::clamp(std::ceil(z.Span() / step), 1.0, 2000.0));
  const double du = u.Span() / static_cast<double>(nu), dz = z.Span() / static_cast<double>(nz);
  doc.BeginGroup("shape-rendering=\"crispEdges\"");
  for (std::size_t j = 0; j < nz; ++j) {
    const double zc = z.lo + (static_cast<double>(j) + 0.5) * dz;
    Cell run = kNone;
    std::size_t start = 0;
    for (std::size_t i = 0; i <= nu; ++i) {
      const Cell c = i < nu ? cls.At(at(u.lo + (static_cast<double>(i) + 0.5) * du, zc)) : kNone;
      if (c == run) continue;
      if (run != kNone) {
        const double x0 = f.X(u.lo + static_cast<double>(start) * du), x1 = f.X(u.lo + static_cast<double>(i) * du);
        const double y0 = f.Y(z.lo + static_cast<double>(j + 1) * dz), y1 = f.Y(z.lo + static_cast<double>(j) * dz);
        doc.Rect(x0, y0, x1 - x0 + 0.3, y1 - y0 + 0.3, CellFill(run));
      }
      run = c;
      start = i;
    }
  }
  doc.EndGroup();
}

// Appends a point if it is at least 0.6 px from the last one.
void AddPoint(Points& pts, double x, double y);

// A soil profile along a line, broken where it leaves the soil grid.
template <typename XY>
std::vector<Points> Profile(const svg::Frame& f, const SoilModel& soil, const XY& xy, bool final_surface) {
  std::vector<Points> lines(1);
  const svg::Range u = f.XRange();
  const double step = soil.Grid().cell_m;
  const auto n = static_cast<std::size_t>(std::clamp(std::ceil(u.Span() / step), 1.0, 20000.0));
  for (std::size_t i = 0; i <= n; ++i) {
    const double s = u.lo + u.Span() * static_cast<double>(i) / static_cast<double>(n);
    const auto [x, y] = xy(s);
    const std::optional<double> h = final_surface ? soil.ZAt(x, y) : soil.InitialZAt(x, y);
    if (!h) {
      if (!lines.back().empty()) lines.emplace_back();
      continue;
    }
    AddPoint(lines.back(), f.X(s), f.Y(*h));
  }
  return lines;
}

// The initial soil dashed, the final solid.
void DrawProfiles(svg::Document& doc, const std::vector<Points>& initial, const std::vector<Points>& final_);

}  // namespace tools::sim::picture
