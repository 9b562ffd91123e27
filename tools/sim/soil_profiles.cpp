// soil_profiles.svg: the soil before and after, along the arm plane and
// across it through the deepest cut, with the stencil (pictures.hpp).
#include <algorithm>
#include <cmath>

#include "tools/sim/picture_scene.hpp"
#include "tools/sim/picture_sections.hpp"
#include "tools/sim/pictures.hpp"

namespace tools::sim {
namespace {

using picture::kInf;
using picture::Scene;
using svg::Document;
using svg::Frame;
using svg::Range;

struct DeepestCut {
  Vec3 point;
  double depth_m = 0;
  bool in_dig = false;
};

// The deepest cut anywhere, preferring cuts over the stencils' dig area
// (that is where the shape matters); the lowest teeth point when nothing
// was cut.
DeepestCut FindDeepestCut(const Scene& sc, const site::Site& site, const SoilModel& soil) {
  const SoilGrid& g = soil.Grid();
  DeepestCut best;
  best.point = sc.teeth_m.front();
  for (const Vec3& t : sc.teeth_m) {
    if (t.z < best.point.z) best.point = t;
  }
  const mesh::Aabb dig = site.DigBounds();
  for (std::size_t iy = 0; iy < g.ny; ++iy) {
    for (std::size_t ix = 0; ix < g.nx; ++ix) {
      const double d = soil.InitialZ(ix, iy) - soil.Z(ix, iy);
      const double x = g.CentreX(ix), y = g.CentreY(iy);
      const bool in_dig = x >= dig.min.x && x <= dig.max.x && y >= dig.min.y && y <= dig.max.y;
      if (d <= 1e-3 || (best.in_dig && !in_dig)) continue;
      if (d > best.depth_m || (in_dig && !best.in_dig)) {
        best.depth_m = d;
        best.in_dig = in_dig;
        best.point = {x, y, soil.Z(ix, iy)};
      }
    }
  }
  return best;
}

// Along the arm plane: the cut's extent (or the teeth path's), 1 m wider.
Range LongitudinalRange(const Scene& sc, const SoilModel& soil) {
  const SoilGrid& g = soil.Grid();
  Range ul{kInf, -kInf};
  // Over the whole grid: the farthest corner from the swing axis bounds s.
  double reach = 0;
  for (const double cx : {g.x0_m, g.x0_m + g.cell_m * static_cast<double>(g.nx)}) {
    for (const double cy : {g.y0_m, g.y0_m + g.cell_m * static_cast<double>(g.ny)}) {
      reach = std::max(reach, std::hypot(cx - sc.origin_m.x, cy - sc.origin_m.y));
    }
  }
  for (double s = -reach; s <= reach; s += g.cell_m) {
    const Vec3 p = sc.At(s, 0);
    const auto h0 = soil.InitialZAt(p.x, p.y), h1 = soil.ZAt(p.x, p.y);
    if (h0 && h1 && *h0 - *h1 > 1e-3) {
      ul.lo = std::min(ul.lo, s);
      ul.hi = std::max(ul.hi, s);
    }
  }
  if (!(ul.lo <= ul.hi)) {
    for (const Vec3& t : sc.teeth_m) {
      ul.lo = std::min(ul.lo, sc.S(t));
      ul.hi = std::max(ul.hi, sc.S(t));
    }
  }
  return {ul.lo - 1.0, ul.hi + 1.0};
}

struct Panel {
  std::string title;
  std::string x_label;
  Vec3 start;  // u = 0
  double dir_x, dir_y;
  Range u;
};

std::vector<Panel> ProfilePanels(const Scene& sc, const SoilModel& soil, const DeepestCut& deepest) {
  const double ch = std::cos(sc.heading_rad), sh = std::sin(sc.heading_rad);
  const Vec3 centre_line = {sc.origin_m.x, sc.origin_m.y, 0};
  // Transverse: across the arm plane through the deepest point.
  const double width = std::max(2.0, soil.EdgeWidthM() + 1.5);
  return {
      {"along the arm plane (heading " + picture::Fmt("%.1f", sc.heading_rad * 180.0 / 3.14159265358979323846) +
           " deg)",
       "distance from the swing axis (m)", centre_line, ch, sh, LongitudinalRange(sc, soil)},
      {std::string("across the arm plane, through the deepest cut") + (deepest.in_dig ? " in the dig area" : "") +
           " at x = " + picture::Fmt("%.2f", deepest.point.x) + ", y = " + picture::Fmt("%.2f", deepest.point.y),
       "lateral offset, positive to the left of the arm (m)",
       {deepest.point.x, deepest.point.y, 0},
       -sh,
       ch,
       {-width, width}},
  };
}

constexpr double kPanelH = 280, kGap = 90;

// Panel k: its sampled section and both soil profiles, in a frame whose
// height spans both profiles along the line plus some depth below.
void DrawPanel(Document& doc, std::size_t k, const Panel& p, const picture::Classifier& cls, const SoilModel& soil,
               double fallback_z, const PictureOptions& options) {
  const SoilGrid& g = soil.Grid();
  const auto xy = [&](double u) { return std::make_pair(p.start.x + u * p.dir_x, p.start.y + u * p.dir_y); };
  double z_lo = kInf, z_hi = -kInf;
  for (double u = p.u.lo; u <= p.u.hi; u += g.cell_m) {
    const auto [x, y] = xy(u);
    for (const auto h : {soil.InitialZAt(x, y), soil.ZAt(x, y)}) {
      if (h) {
        z_lo = std::min(z_lo, *h);
        z_hi = std::max(z_hi, *h);
      }
    }
  }
  if (!(z_lo <= z_hi)) z_lo = z_hi = fallback_z;
  const Range zr{z_lo - 0.5, z_hi + 0.3};
  const double top = picture::kTop + static_cast<double>(k) * (kPanelH + kGap);
  const Frame f(p.u, zr, picture::kLeft, top, picture::kPlotW, kPanelH, false);
  doc.Text(picture::kLeft, top - 8, p.title + picture::Fmt(" (vertical exaggeration x%.1f)", f.ScaleY() / f.ScaleX()),
           12, "start");
  const std::string clip = "panel" + std::to_string(k);
  doc.ClipToFrame(clip, f);
  doc.BeginGroup("clip-path=\"url(#" + clip + ")\"");
  picture::DrawSectionFill(
      doc, f, cls,
      [&](double u, double z) {
        return Vec3{p.start.x + u * p.dir_x, p.start.y + u * p.dir_y, z};
      },
      options.section_step_m > 0 ? options.section_step_m : std::max(p.u.Span(), 0.0) / 300.0);
  picture::DrawProfiles(doc, picture::Profile(f, soil, xy, false), picture::Profile(f, soil, xy, true));
  doc.EndGroup();
  svg::DrawAxes(doc, f, p.x_label, "z (m)");
}

}  // namespace

std::string SoilProfilesSvg(const RunTrace& trace, const site::Site& site, const SoilModel& soil,
                            const PictureOptions& options) {
  const Scene sc = picture::BuildScene(trace, soil, options);
  const DeepestCut deepest = FindDeepestCut(sc, site, soil);
  const bool cut = deepest.depth_m > 1e-3;
  const std::vector<Panel> panels = ProfilePanels(sc, soil, deepest);

  const double page_h = picture::kTop + 2 * kPanelH + kGap + 70;
  const std::string title = picture::RunName(trace) + ": soil before and after" + (cut ? "" : " (no soil was cut)");
  Document doc(picture::kPageW, page_h, title);
  doc.Title(title);
  doc.AddDef(picture::kBeyondPattern);
  const picture::Classifier cls(site, soil);
  for (std::size_t k = 0; k < panels.size(); ++k) DrawPanel(doc, k, panels[k], cls, soil, deepest.point.z, options);
  svg::DrawLegend(doc, picture::kLegendX, picture::kTop, picture::RegionLegend(), picture::kLegendW);
  return doc.Finish();
}

}  // namespace tools::sim
