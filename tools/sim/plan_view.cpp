// plan_view.svg: obstacle footprints, the cut depth map, the teeth path and
// the machine's spheres seen from above (pictures.hpp). Drawn in layers,
// bottom first: footprints, dig area, spheres, cut depth, section line,
// teeth path; then the axes, the legend with the depth colour bar, and the
// moment list.
#include <algorithm>
#include <cmath>

#include "core/kinematics/excavator_kinematics.hpp"
#include "tools/sim/picture_scene.hpp"
#include "tools/sim/picture_sections.hpp"
#include "tools/sim/pictures.hpp"

namespace tools::sim {
namespace {

using picture::Points;
using picture::Scene;
using picture::Snapshot;
using svg::Document;
using svg::Frame;
using svg::LegendEntry;
using svg::Range;

constexpr std::size_t kMaxTrianglesDrawn = 50000;
constexpr int kDepthLevels = 8;  // colour steps of the cut depth

bool HasDigArea(const mesh::Aabb& dig) { return dig.min.x <= dig.max.x && dig.min.y <= dig.max.y; }

// Window: the swing axis, every moment's spheres, the teeth path, the dig
// area and the cut; also the deepest cut.
picture::Bounds2 PlanBounds(const Scene& sc, const site::Site& site, const SoilModel& soil, double& max_depth) {
  const SoilGrid& g = soil.Grid();
  picture::Bounds2 b;
  b.AddBox(sc.origin_m.x, sc.origin_m.y, 1.0);
  for (const Snapshot& s : sc.snaps) {
    for (const auto& link : s.spheres) {
      for (const WorldSphere& w : link) b.AddBox(w.centre_m.x, w.centre_m.y, w.radius_m);
    }
  }
  for (const Vec3& t : sc.teeth_m) b.Add(t.x, t.y);
  const mesh::Aabb dig = site.DigBounds();
  if (HasDigArea(dig)) {
    b.Add(dig.min.x, dig.min.y);
    b.Add(dig.max.x, dig.max.y);
  }
  max_depth = 0;
  for (std::size_t iy = 0; iy < g.ny; ++iy) {
    for (std::size_t ix = 0; ix < g.nx; ++ix) {
      const double d = soil.InitialZ(ix, iy) - soil.Z(ix, iy);
      if (d > 1e-3) b.AddBox(g.CentreX(ix), g.CentreY(iy), g.cell_m);
      max_depth = std::max(max_depth, d);
    }
  }
  return b;
}

std::vector<LegendEntry> PlanLegend(const RunTrace& trace) {
  std::vector<LegendEntry> legend = {
      {LegendEntry::Kind::kFill, picture::kStencilColour, "stencil footprint", 0.5},
      {LegendEntry::Kind::kFill, picture::kOtherColour, "other obstacles", 0.8},
      {LegendEntry::Kind::kDashed, picture::kDigOutlineColour, "dig area (bounds)", 1},
      {LegendEntry::Kind::kLine, picture::kTeethColour, "teeth path", 1},
      {LegendEntry::Kind::kDashed, "#555555", "side view section", 1},
  };
  for (std::size_t l = 0; l < trace.link_spheres.size(); ++l) {
    legend.push_back(
        {LegendEntry::Kind::kCircle, picture::LinkColour(l),
         picture::LinkName(trace, l) + (l == core::kLinkBucket ? " spheres (every moment)" : " spheres (moment 1)"),
         1});
  }
  return legend;
}

// The window asked for (the frame widens one axis of it for equal scale).
struct PlanWindowM {
  Range x, y;
};

// An obstacle too big to draw by triangles (or with none): its box, clamped
// near the window.
void DrawFootprintBox(Document& doc, const Frame& f, const PlanWindowM& w, const mesh::Aabb& a,
                      const std::string& style) {
  const Range xr = w.x, yr = w.y;
  const double x0 = std::clamp(a.min.x, xr.lo - 1e3, xr.hi + 1e3), x1 = std::clamp(a.max.x, xr.lo - 1e3, xr.hi + 1e3);
  const double y0 = std::clamp(a.min.y, yr.lo - 1e3, yr.hi + 1e3), y1 = std::clamp(a.max.y, yr.lo - 1e3, yr.hi + 1e3);
  if (std::isfinite(x0) && std::isfinite(x1) && std::isfinite(y0) && std::isfinite(y1)) {
    doc.Rect(f.X(x0), f.Y(y1), f.Length(x1 - x0), f.Length(y1 - y0), style);
  }
}

// One path per obstacle, filled once (nonzero rule over consistently
// oriented triangles), so overlapping faces do not darken or cancel.
void DrawFootprintTriangles(Document& doc, const Frame& f, const std::vector<mesh::Triangle>& tris,
                            const std::string& style) {
  svg::PathBuilder pb;
  for (const mesh::Triangle& t : tris) {
    const double ax = f.X(t.a.x), ay = f.Y(t.a.y), bx = f.X(t.b.x), by = f.Y(t.b.y), cx = f.X(t.c.x), cy = f.Y(t.c.y);
    if (!std::isfinite(ax + ay + bx + by + cx + cy)) continue;
    const double cross = (bx - ax) * (cy - ay) - (cx - ax) * (by - ay);
    if (std::fabs(cross) < 0.05) continue;  // vertical faces project to nothing
    if (std::max({ax, bx, cx}) < f.LeftPx() || std::min({ax, bx, cx}) > f.LeftPx() + f.WidthPx() ||
        std::max({ay, by, cy}) < f.TopPx() || std::min({ay, by, cy}) > f.TopPx() + f.HeightPx()) {
      continue;
    }
    pb.MoveTo(ax, ay);
    if (cross > 0) {
      pb.LineTo(bx, by);
      pb.LineTo(cx, cy);
    } else {
      pb.LineTo(cx, cy);
      pb.LineTo(bx, by);
    }
    pb.Close();
  }
  doc.Path(pb.Data(), style);
}

// Obstacle footprints: their triangles projected on x-y.
void DrawFootprints(Document& doc, const Frame& f, const PlanWindowM& w, const site::Site& site) {
  for (const site::Obstacle* o : site.AllObstacles()) {
    const std::string style =
        o->IsStencil() ? std::string("fill=\"") + picture::kStencilColour + "\" fill-opacity=\"0.5\" stroke=\"none\""
                       : std::string("fill=\"") + picture::kOtherColour + "\" fill-opacity=\"0.8\" stroke=\"none\"";
    const std::vector<mesh::Triangle> tris = o->Triangulate();
    if (tris.size() > kMaxTrianglesDrawn || tris.empty()) {
      DrawFootprintBox(doc, f, w, o->Bounds(), style);
    } else {
      DrawFootprintTriangles(doc, f, tris, style);
    }
  }
}

// The stencils' dig area (its bounding box), for orientation.
void DrawDigArea(Document& doc, const Frame& f, const mesh::Aabb& dig) {
  if (!HasDigArea(dig)) return;
  doc.Rect(f.X(dig.min.x), f.Y(dig.max.y), f.Length(dig.max.x - dig.min.x), f.Length(dig.max.y - dig.min.y),
           std::string("fill=\"none\" stroke=\"") + picture::kDigOutlineColour +
               "\" stroke-width=\"1.2\" stroke-dasharray=\"5,3\"");
}

// Spheres under the cut map, thin: the whole machine at the first moment,
// the bucket at every moment.
void DrawPlanSpheres(Document& doc, const Frame& f, const Scene& sc) {
  for (std::size_t m = 0; m < sc.snaps.size(); ++m) {
    const Snapshot& s = sc.snaps[m];
    for (std::size_t l = 0; l < s.spheres.size(); ++l) {
      const bool bucket = l == core::kLinkBucket;
      if (!bucket && m != 0) continue;
      const double op = bucket ? picture::MomentOpacity(m, sc.snaps.size()) : 0.8;
      doc.BeginGroup("fill=\"none\" stroke=\"" + picture::LinkColour(l) + "\" stroke-width=\"0.6\" stroke-opacity=\"" +
                     svg::Num(op) + "\"");
      for (const WorldSphere& w : s.spheres[l]) {
        doc.Circle(f.X(w.centre_m.x), f.Y(w.centre_m.y), std::max(0.3, f.Length(w.radius_m)), "");
      }
      doc.EndGroup();
    }
  }
}

// Cut depth: one rectangle per run of cells at the same level.
void DrawCutDepth(Document& doc, const Frame& f, const SoilModel& soil, double max_depth) {
  const SoilGrid& g = soil.Grid();
  const auto level = [&](double d) {
    if (d <= 1e-3 || max_depth <= 0) return -1;
    return std::min(kDepthLevels - 1, static_cast<int>(d / max_depth * kDepthLevels));
  };
  doc.BeginGroup("shape-rendering=\"crispEdges\" fill-opacity=\"0.85\"");
  for (std::size_t iy = 0; iy < g.ny; ++iy) {
    int run = -1;
    std::size_t start = 0;
    for (std::size_t ix = 0; ix <= g.nx; ++ix) {
      const int lv = ix < g.nx ? level(soil.InitialZ(ix, iy) - soil.Z(ix, iy)) : -1;
      if (lv == run) continue;
      if (run >= 0) {
        const double x0 = g.x0_m + static_cast<double>(start) * g.cell_m,
                     x1 = g.x0_m + static_cast<double>(ix) * g.cell_m;
        const double y0 = g.y0_m + static_cast<double>(iy) * g.cell_m;
        doc.Rect(f.X(x0), f.Y(y0 + g.cell_m), f.Length(x1 - x0) + 0.2, f.Length(g.cell_m) + 0.2,
                 "fill=\"" + svg::RampColour((run + 0.5) / kDepthLevels) + "\"");
      }
      run = lv;
      start = ix;
    }
  }
  doc.EndGroup();
}

// The side view's section line, from the swing axis along its heading, and
// the swing axis's cross.
void DrawSectionLine(Document& doc, const Frame& f, const PlanWindowM& w, const Scene& sc) {
  const double reach = std::max(std::hypot(w.x.Span(), w.y.Span()), 1.0);
  doc.Line(f.X(sc.origin_m.x), f.Y(sc.origin_m.y), f.X(sc.origin_m.x + reach * std::cos(sc.heading_rad)),
           f.Y(sc.origin_m.y + reach * std::sin(sc.heading_rad)),
           R"(stroke="#555555" stroke-width="1" stroke-dasharray="6,4")");
  doc.Line(f.X(sc.origin_m.x) - 6, f.Y(sc.origin_m.y), f.X(sc.origin_m.x) + 6, f.Y(sc.origin_m.y),
           R"(stroke="#000" stroke-width="1.2")");
  doc.Line(f.X(sc.origin_m.x), f.Y(sc.origin_m.y) - 6, f.X(sc.origin_m.x), f.Y(sc.origin_m.y) + 6,
           R"(stroke="#000" stroke-width="1.2")");
  doc.Text(f.X(sc.origin_m.x) + 8, f.Y(sc.origin_m.y) + 14, "swing axis", 10);
}

// The teeth path and each moment's number at the teeth.
void DrawPlanTeeth(Document& doc, const Frame& f, const Scene& sc) {
  Points path;
  for (const Vec3& t : sc.teeth_m) picture::AddPoint(path, f.X(t.x), f.Y(t.y));
  doc.Polyline(path, std::string("fill=\"none\" stroke=\"") + picture::kTeethColour + "\" stroke-width=\"1.2\"");
  for (std::size_t m = 0; m < sc.snaps.size(); ++m) {
    const Snapshot& s = sc.snaps[m];
    doc.Text(f.X(s.teeth_m.x) + 4, f.Y(s.teeth_m.y) - 4, std::to_string(m + 1), 11, "start", "font-weight=\"bold\"");
  }
}

// The cut depth's colour bar under the legend, from y; returns the y below it.
double DrawDepthBar(Document& doc, double y, double max_depth) {
  const double x = picture::kLegendX;
  doc.Text(x, y, max_depth > 1e-3 ? "cut depth (m):" : "cut depth: no soil was cut", 11, "start",
           "font-weight=\"bold\"");
  if (max_depth > 1e-3) {
    for (int k = 0; k < kDepthLevels; ++k) {
      const double yy = y + 6 + 15 * k;
      doc.Rect(x, yy, 24, 13,
               "fill=\"" + svg::RampColour((k + 0.5) / kDepthLevels) + "\" stroke=\"#444\" stroke-width=\"0.4\"");
      doc.Text(x + 30, yy + 10,
               picture::Fmt("%.3f", max_depth * k / kDepthLevels) + " - " +
                   picture::Fmt("%.3f", max_depth * (k + 1) / kDepthLevels),
               10);
    }
  }
  return y + 6 + 15 * kDepthLevels + 20;
}

}  // namespace

std::string PlanViewSvg(const RunTrace& trace, const site::Site& site, const SoilModel& soil,
                        const PictureOptions& options) {
  const Scene sc = picture::BuildScene(trace, soil, options);
  double max_depth = 0;
  const picture::Bounds2 b = PlanBounds(sc, site, soil, max_depth);
  const PlanWindowM w{{b.x_lo - 1.0, b.x_hi + 1.0}, {b.y_lo - 1.0, b.y_hi + 1.0}};
  const double plot_h = std::clamp(picture::kPlotW * w.y.Span() / w.x.Span(), 300.0, 760.0);
  const Frame f(w.x, w.y, picture::kLeft, picture::kTop, picture::kPlotW, plot_h, true);

  const std::vector<LegendEntry> legend = PlanLegend(trace);
  const double page_h = picture::PageHeight(plot_h, legend.size() + kDepthLevels + 2, sc.snaps.size());
  const std::string title = picture::RunName(trace) + ": plan view, soil cut depth";
  Document doc(picture::kPageW, page_h, title);
  doc.Title(title);
  doc.ClipToFrame("plot", f);
  doc.BeginGroup("clip-path=\"url(#plot)\"");
  DrawFootprints(doc, f, w, site);
  DrawDigArea(doc, f, site.DigBounds());
  DrawPlanSpheres(doc, f, sc);
  DrawCutDepth(doc, f, soil, max_depth);
  DrawSectionLine(doc, f, w, sc);
  DrawPlanTeeth(doc, f, sc);
  doc.EndGroup();
  svg::DrawAxes(doc, f, "x (m)", "y (m)");
  svg::DrawLegend(doc, picture::kLegendX, picture::kTop, legend, picture::kLegendW);
  const double y = DrawDepthBar(doc, picture::kTop + 8 + 16 * static_cast<double>(legend.size()) + 20, max_depth);
  picture::DrawMomentList(doc, picture::kLegendX, y, sc);
  return doc.Finish();
}

}  // namespace tools::sim
