// side_view.svg: a vertical section in the arm plane (pictures.hpp).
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

// Window: the spheres' sections, the teeth path, the swing axis and the soil
// along the section.
picture::Bounds2 SideWindow(const Scene& sc, const SoilModel& soil) {
  picture::Bounds2 b;
  b.Add(0, sc.origin_m.z);
  for (const Snapshot& s : sc.snaps) {
    for (const auto& link : s.spheres) {
      for (const WorldSphere& w : link) {
        if (const auto sec = picture::SphereSection(sc, s.heading_rad, w)) {
          const auto [u, z, r] = *sec;
          b.AddBox(u, z, r);
        }
      }
    }
  }
  for (const Vec3& t : sc.teeth_m) b.Add(sc.S(t), t.z);
  for (double s = b.x_lo; s <= b.x_hi; s += soil.Grid().cell_m) {
    const Vec3 p = sc.At(s, 0);
    if (const auto h = soil.ZAt(p.x, p.y)) b.Add(s, *h);
    if (const auto h = soil.InitialZAt(p.x, p.y)) b.Add(s, *h);
  }
  return b;
}

std::vector<LegendEntry> SideLegend(const RunTrace& trace) {
  std::vector<LegendEntry> legend = picture::RegionLegend();
  legend.push_back({LegendEntry::Kind::kLine, picture::kTeethColour, "teeth path (projected)", 1});
  for (std::size_t l = 0; l < trace.link_spheres.size(); ++l) {
    legend.push_back({LegendEntry::Kind::kCircle, picture::LinkColour(l), picture::LinkName(trace, l) + " spheres", 1});
  }
  return legend;
}

// Each moment's sphere sections, in its own arm plane, and its number at the
// teeth.
void DrawSideMoments(Document& doc, const Frame& f, const Scene& sc) {
  for (std::size_t m = 0; m < sc.snaps.size(); ++m) {
    const Snapshot& s = sc.snaps[m];
    const double op = picture::MomentOpacity(m, sc.snaps.size());
    doc.BeginGroup("stroke-opacity=\"" + svg::Num(op) + "\"");
    for (std::size_t l = 0; l < s.spheres.size(); ++l) {
      const bool bucket = l == core::kLinkBucket;
      const std::string style = "stroke=\"" + picture::LinkColour(l) + "\" stroke-width=\"" + (bucket ? "1.4" : "0.7") +
                                "\" fill=\"" + (bucket ? picture::LinkColour(l) : std::string("none")) + "\"" +
                                (bucket ? " fill-opacity=\"0.12\"" : "");
      for (const WorldSphere& w : s.spheres[l]) {
        if (const auto sec = picture::SphereSection(sc, s.heading_rad, w)) {
          const auto [u, z, r] = *sec;
          // Each moment in its own arm plane: s along that moment's heading.
          doc.Circle(f.X(u), f.Y(z), std::max(0.3, f.Length(r)), style);
        }
      }
    }
    doc.EndGroup();
    const double u = (s.teeth_m.x - sc.origin_m.x) * std::cos(s.heading_rad) +
                     (s.teeth_m.y - sc.origin_m.y) * std::sin(s.heading_rad);
    doc.Text(f.X(u) + 4, f.Y(s.teeth_m.z) - 4, std::to_string(m + 1), 11, "start",
             "fill=\"#000\" font-weight=\"bold\"");
  }
}

}  // namespace

std::string SideViewSvg(const RunTrace& trace, const site::Site& site, const SoilModel& soil,
                        const PictureOptions& options) {
  const Scene sc = picture::BuildScene(trace, soil, options);
  const picture::Bounds2 b = SideWindow(sc, soil);
  const Range xr{b.x_lo - 0.5, b.x_hi + 0.5}, zr{b.y_lo - 0.8, b.y_hi + 0.4};
  const double plot_h = std::clamp(picture::kPlotW * zr.Span() / xr.Span(), 260.0, 620.0);
  const Frame f(xr, zr, picture::kLeft, picture::kTop, picture::kPlotW, plot_h, true);

  const std::vector<LegendEntry> legend = SideLegend(trace);
  const double page_h = picture::PageHeight(plot_h, legend.size(), sc.snaps.size());
  const std::string title = picture::RunName(trace) + ": side view in the arm plane (heading " +
                            picture::Fmt("%.1f", sc.heading_rad * 180.0 / 3.14159265358979323846) + " deg)";
  Document doc(picture::kPageW, page_h, title);
  doc.Title(title);
  doc.AddDef(picture::kBeyondPattern);
  doc.ClipToFrame("plot", f);
  doc.BeginGroup("clip-path=\"url(#plot)\"");
  picture::DrawSectionFill(
      doc, f, picture::Classifier(site, soil), [&](double s, double z) { return sc.At(s, z); }, options.section_step_m);
  const auto xy = [&](double s) {
    const Vec3 p = sc.At(s, 0);
    return std::make_pair(p.x, p.y);
  };
  picture::DrawProfiles(doc, picture::Profile(f, soil, xy, false), picture::Profile(f, soil, xy, true));
  // Swing axis.
  doc.Line(f.X(0), f.TopPx(), f.X(0), f.TopPx() + f.HeightPx(),
           R"(stroke="#999" stroke-width="0.8" stroke-dasharray="1,3")");
  Points path;
  for (const Vec3& t : sc.teeth_m) picture::AddPoint(path, f.X(sc.S(t)), f.Y(t.z));
  doc.Polyline(path, std::string("fill=\"none\" stroke=\"") + picture::kTeethColour + "\" stroke-width=\"1.2\"");
  DrawSideMoments(doc, f, sc);
  doc.EndGroup();
  svg::DrawAxes(doc, f, "distance from the swing axis along the arm heading (m)", "height z (m)");
  svg::DrawLegend(doc, picture::kLegendX, picture::kTop, legend, picture::kLegendW);
  picture::DrawMomentList(doc, picture::kLegendX, picture::kTop + 8 + 16 * static_cast<double>(legend.size()) + 22, sc);
  return doc.Finish();
}

}  // namespace tools::sim
