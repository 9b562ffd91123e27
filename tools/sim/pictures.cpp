#include "tools/sim/pictures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <system_error>

#include "core/kinematics/excavator_kinematics.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/sim/svg.hpp"

namespace tools::sim {
namespace {

using svg::Document;
using svg::Frame;
using svg::LegendEntry;
using svg::Num;
using svg::Range;
using Points = std::vector<std::pair<double, double>>;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Page layout (pixels): plot on the left, legend on the right.
constexpr double kLeft = 80, kTop = 50, kPlotW = 760, kLegendW = 250;
constexpr double kLegendX = kLeft + kPlotW + 25;
constexpr double kPageW = kLegendX + kLegendW + 15;

const char* const kLinkColours[] = {"#6b6b6b", "#1f77b4", "#2ca02c", "#9467bd", "#d62728"};
// Opaque pastel fills: sampled sections are drawn as abutting rectangles,
// and translucent ones would darken where they overlap.
constexpr const char* kStencilColour = "#9dbbe6";
constexpr const char* kOtherColour = "#b4b4b4";
constexpr const char* kTargetColour = "#f2c65a";     // still to dig
constexpr const char* kTargetDugColour = "#fbeecb";  // dug
// Stencil solid that was dug: red and black stripes, unlike anything else.
constexpr const char* kBeyondFill = "url(#beyond)";
constexpr const char* kBeyondPattern =
    "<pattern id=\"beyond\" width=\"8\" height=\"8\" patternUnits=\"userSpaceOnUse\" "
    "patternTransform=\"rotate(45)\"><rect width=\"8\" height=\"8\" fill=\"#ff1a1a\"/>"
    "<rect width=\"3\" height=\"8\" fill=\"#000000\"/></pattern>";
constexpr const char* kDigOutlineColour = "#d08000";
constexpr const char* kInitialSoilColour = "#8b5a2b";
constexpr const char* kFinalSoilColour = "#111111";
constexpr const char* kTeethColour = "#e6007e";
constexpr std::size_t kMaxTrianglesDrawn = 50000;

std::string Fmt(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string LinkColour(std::size_t l) { return l < 5 ? kLinkColours[l] : "#17becf"; }

std::string LinkName(const RunTrace& trace, std::size_t l) {
  if (l < trace.link_names.size() && !trace.link_names[l].empty()) return trace.link_names[l];
  static const char* const kNames[] = {"tracks", "house", "boom", "stick", "bucket"};
  return l < 5 ? kNames[l] : "link " + std::to_string(l);
}

struct Snapshot {
  PictureMoment moment;
  std::vector<std::vector<WorldSphere>> spheres;
  double heading_rad = 0;
  Vec3 teeth_m;
};

// What all three pictures share.
struct Scene {
  Vec3 origin_m;           // the swing axis (base position)
  double heading_rad = 0;  // the side view's plane
  std::vector<Snapshot> snaps;
  std::vector<Vec3> teeth_m;

  double S(const Vec3& p) const {
    return (p.x - origin_m.x) * std::cos(heading_rad) + (p.y - origin_m.y) * std::sin(heading_rad);
  }
  Vec3 At(double s, double z) const {
    return {origin_m.x + s * std::cos(heading_rad), origin_m.y + s * std::sin(heading_rad), z};
  }
};

Scene BuildScene(const RunTrace& trace, const SoilModel& soil, const PictureOptions& options) {
  ValidateTrace(trace);
  Scene sc;
  sc.origin_m = {UmToM(trace.params.base_position_um.x), UmToM(trace.params.base_position_um.y),
                 UmToM(trace.params.base_position_um.z)};
  const std::size_t section = SectionSample(trace, soil, options);
  sc.heading_rad = AngleToRad(core::ForwardKinematics(trace.params, trace.samples[section].actual).arm_heading);
  for (const PictureMoment& m : PictureMoments(trace, options.max_moments)) {
    Snapshot s;
    s.moment = m;
    const TraceSample& ts = trace.samples[m.sample];
    s.spheres = PoseSpheres(trace, ts.actual);
    s.heading_rad = AngleToRad(core::ForwardKinematics(trace.params, ts.actual).arm_heading);
    s.teeth_m = ts.teeth_m;
    sc.snaps.push_back(std::move(s));
  }
  sc.teeth_m.reserve(trace.samples.size());
  for (const TraceSample& s : trace.samples) sc.teeth_m.push_back(s.teeth_m);
  return sc;
}

// Sphere section by the vertical plane through the swing axis at `heading`:
// (s, z, radius) or nothing when the sphere misses the plane.
std::optional<std::tuple<double, double, double>> SphereSection(const Scene& sc, double heading, const WorldSphere& w) {
  const double dx = w.centre_m.x - sc.origin_m.x, dy = w.centre_m.y - sc.origin_m.y;
  const double s = dx * std::cos(heading) + dy * std::sin(heading);
  const double d = -dx * std::sin(heading) + dy * std::cos(heading);
  if (std::fabs(d) >= w.radius_m) return std::nullopt;
  return std::make_tuple(s, w.centre_m.z, std::sqrt(w.radius_m * w.radius_m - d * d));
}

struct Bounds2 {
  double x_lo = kInf, x_hi = -kInf, y_lo = kInf, y_hi = -kInf;
  void Add(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x_lo = std::min(x_lo, x);
    x_hi = std::max(x_hi, x);
    y_lo = std::min(y_lo, y);
    y_hi = std::max(y_hi, y);
  }
  void AddBox(double x, double y, double r) {
    Add(x - r, y - r);
    Add(x + r, y + r);
  }
  bool Valid() const { return x_lo <= x_hi && y_lo <= y_hi; }
};

enum Cell : int { kNone = 0, kStencil, kBeyond, kOther, kTarget, kTargetDug };

// Which region a point of a section is in, with a bounding-box pre-test so
// that costly obstacles (meshes) are only asked near themselves.
class Classifier {
 public:
  Classifier(const site::Site& site, const SoilModel& soil) : site_(site), soil_(soil) {
    for (const auto& o : site.obstacles) {
      if (!o) throw ToolError(site.path, "obstacles", "null obstacle");
      bounds_.push_back(o->Bounds());
    }
  }
  Cell At(const Vec3& p) const {
    bool other = false;
    for (std::size_t i = 0; i < bounds_.size(); ++i) {
      const mesh::Aabb& b = bounds_[i];
      constexpr double kPad = 1e-9;
      if (p.x < b.min.x - kPad || p.x > b.max.x + kPad || p.y < b.min.y - kPad || p.y > b.max.y + kPad ||
          p.z < b.min.z - kPad || p.z > b.max.z + kPad) {
        continue;
      }
      if (!site_.obstacles[i]->Inside(p)) continue;
      if (site_.obstacles[i]->IsStencil()) return Dug(p) ? kBeyond : kStencil;
      other = true;
    }
    if (other) return kOther;
    const std::optional<double> h = soil_.InitialZAt(p.x, p.y);
    if (h && p.z <= *h && site_.InDigVolume(p)) return Dug(p) ? kTargetDug : kTarget;
    return kNone;
  }

 private:
  // Between the final and the initial ground: removed soil.
  bool Dug(const Vec3& p) const {
    const std::optional<double> h0 = soil_.InitialZAt(p.x, p.y), h1 = soil_.ZAt(p.x, p.y);
    return h0 && h1 && p.z > *h1 && p.z <= *h0;
  }

  const site::Site& site_;
  const SoilModel& soil_;
  std::vector<mesh::Aabb> bounds_;
};

std::string CellFill(Cell c) {
  switch (c) {
    case kStencil: return std::string("fill=\"") + kStencilColour + "\"";
    case kOther: return std::string("fill=\"") + kOtherColour + "\"";
    case kTarget: return std::string("fill=\"") + kTargetColour + "\"";
    case kTargetDug: return std::string("fill=\"") + kTargetDugColour + "\"";
    case kBeyond: return std::string("fill=\"") + kBeyondFill + "\"";
    case kNone: break;
  }
  return "fill=\"none\"";
}

// Fills the frame's window of a vertical section (points at(u, z)) with the
// classified regions, one rectangle per run of equal cells in a row.
template <typename At>
void DrawSectionFill(Document& doc, const Frame& f, const Classifier& cls, const At& at, double step) {
  const Range u = f.XRange(), z = f.YRange();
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
void AddPoint(Points& pts, double x, double y) {
  if (!pts.empty()) {
    const double dx = x - pts.back().first, dy = y - pts.back().second;
    if (dx * dx + dy * dy < 0.36) return;
  }
  pts.emplace_back(x, y);
}

// A soil profile along a line, broken where it leaves the soil grid.
template <typename XY>
std::vector<Points> Profile(const Frame& f, const SoilModel& soil, const XY& xy, bool final_surface) {
  std::vector<Points> lines(1);
  const Range u = f.XRange();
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

void DrawProfiles(Document& doc, const Frame& f, const std::vector<Points>& initial,
                  const std::vector<Points>& final_) {
  for (const Points& p : initial) {
    doc.Polyline(p, std::string("fill=\"none\" stroke=\"") + kInitialSoilColour +
                        "\" stroke-width=\"1.6\" stroke-dasharray=\"6,4\"");
  }
  for (const Points& p : final_) {
    doc.Polyline(p, std::string("fill=\"none\" stroke=\"") + kFinalSoilColour + "\" stroke-width=\"1.4\"");
  }
  (void)f;
}

std::vector<LegendEntry> RegionLegend() {
  return {
      {LegendEntry::Kind::kFill, kStencilColour, "stencil solid", 1},
      {LegendEntry::Kind::kFill, kOtherColour, "other obstacles", 1},
      {LegendEntry::Kind::kFill, kBeyondFill, "dug beyond the stencil", 1},
      {LegendEntry::Kind::kFill, kTargetColour, "target, still to dig", 1},
      {LegendEntry::Kind::kFill, kTargetDugColour, "target, dug", 1},
      {LegendEntry::Kind::kDashed, kInitialSoilColour, "initial soil", 1},
      {LegendEntry::Kind::kLine, kFinalSoilColour, "final soil", 1},
  };
}

double MomentOpacity(std::size_t i, std::size_t n) {
  return n <= 1 ? 1.0 : 0.35 + 0.65 * static_cast<double>(i) / static_cast<double>(n - 1);
}

// The list of moments under the legend.
void DrawMomentList(Document& doc, double x, double y, const Scene& sc) {
  doc.Text(x, y, "moments (numbers at the teeth):", 11, "start", "font-weight=\"bold\"");
  for (std::size_t i = 0; i < sc.snaps.size(); ++i) {
    std::string line = std::to_string(i + 1) + ": " + sc.snaps[i].moment.label;
    // About 5.5 px per character at 10 px: keep the list inside the page.
    constexpr std::size_t kMaxChars = 44;
    if (line.size() > kMaxChars) line = line.substr(0, kMaxChars - 3) + "...";
    doc.Text(x, y + 15 * static_cast<double>(i + 1), line, 10);
  }
}

double PageHeight(double plot_h, std::size_t legend_rows, std::size_t extra_rows) {
  const double legend_h = 8 + 16 * static_cast<double>(legend_rows) + 30 + 15 * static_cast<double>(extra_rows);
  return std::max(kTop + plot_h + 60, kTop + legend_h + 20);
}

}  // namespace

std::vector<PictureMoment> PictureMoments(const RunTrace& trace, std::size_t max_moments) {
  ValidateTrace(trace);
  const std::size_t n = trace.samples.size();
  std::vector<std::size_t> picks;
  for (std::size_t i = 0; i < n; ++i) {
    const bool first = i == 0 || trace.samples[i].phase != trace.samples[i - 1].phase;
    const bool last = i + 1 == n || trace.samples[i].phase != trace.samples[i + 1].phase;
    if (first || last) picks.push_back(i);
  }
  if (max_moments == 0) max_moments = 1;
  if (picks.size() > max_moments) {
    // Keep the first and the last, and evenly spaced ones between.
    std::vector<std::size_t> kept;
    for (std::size_t k = 0; k < max_moments; ++k) {
      const std::size_t idx =
          max_moments == 1 ? 0 : (k * (picks.size() - 1) + (max_moments - 1) / 2) / (max_moments - 1);
      if (kept.empty() || kept.back() != picks[idx]) kept.push_back(picks[idx]);
    }
    picks = kept;
  }
  std::vector<PictureMoment> out;
  for (const std::size_t i : picks) {
    const TraceSample& s = trace.samples[i];
    std::string phase = s.phase < trace.phases.size() && !trace.phases[s.phase].name.empty()
                            ? trace.phases[s.phase].name
                            : "phase " + std::to_string(s.phase);
    // Long phase names are shortened so the time stays readable in the list.
    constexpr std::size_t kMaxPhaseChars = 24;
    if (phase.size() > kMaxPhaseChars) phase = phase.substr(0, kMaxPhaseChars - 2) + "..";
    const bool first = i == 0 || trace.samples[i].phase != trace.samples[i - 1].phase;
    out.push_back({i, phase + (first ? " start" : " end") +
                          ", t = " + Fmt("%.2f", static_cast<double>(i) * trace.period_s) + " s"});
  }
  return out;
}

std::size_t SectionSample(const RunTrace& trace, const SoilModel& soil, const PictureOptions& options) {
  ValidateTrace(trace);
  if (options.section_sample) {
    if (*options.section_sample >= trace.samples.size()) {
      throw ToolError("pictures", "section_sample",
                      "sample " + std::to_string(*options.section_sample) + " but the trace has " +
                          std::to_string(trace.samples.size()));
    }
    return *options.section_sample;
  }
  for (std::size_t i = 0; i < trace.samples.size(); ++i) {
    const Vec3& t = trace.samples[i].teeth_m;
    const std::optional<double> h = soil.InitialZAt(t.x, t.y);
    if (h && t.z < *h) return i;
  }
  for (std::size_t i = 1; i < trace.samples.size(); ++i) {
    if (trace.samples[i].phase != trace.samples[0].phase) return i;
  }
  return 0;
}

std::string SideViewSvg(const RunTrace& trace, const site::Site& site, const SoilModel& soil,
                        const PictureOptions& options) {
  const Scene sc = BuildScene(trace, soil, options);
  // Window: the spheres' sections, the teeth path and the swing axis.
  Bounds2 b;
  b.Add(0, sc.origin_m.z);
  for (const Snapshot& s : sc.snaps) {
    for (const auto& link : s.spheres) {
      for (const WorldSphere& w : link) {
        if (const auto sec = SphereSection(sc, s.heading_rad, w)) {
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
  const Range xr{b.x_lo - 0.5, b.x_hi + 0.5}, zr{b.y_lo - 0.8, b.y_hi + 0.4};
  const double plot_h = std::clamp(kPlotW * zr.Span() / xr.Span(), 260.0, 620.0);
  const Frame f(xr, zr, kLeft, kTop, kPlotW, plot_h, true);

  std::vector<LegendEntry> legend = RegionLegend();
  legend.push_back({LegendEntry::Kind::kLine, kTeethColour, "teeth path (projected)", 1});
  for (std::size_t l = 0; l < trace.link_spheres.size(); ++l) {
    legend.push_back({LegendEntry::Kind::kCircle, LinkColour(l), LinkName(trace, l) + " spheres", 1});
  }
  const double page_h = PageHeight(plot_h, legend.size(), sc.snaps.size());
  const std::string title = (trace.scenario_name.empty() ? std::string("run") : trace.scenario_name) +
                            ": side view in the arm plane (heading " +
                            Fmt("%.1f", sc.heading_rad * 180.0 / 3.14159265358979323846) + " deg)";
  Document doc(kPageW, page_h, title);
  doc.Title(title);
  doc.AddDef(kBeyondPattern);
  doc.ClipToFrame("plot", f);
  doc.BeginGroup("clip-path=\"url(#plot)\"");
  DrawSectionFill(
      doc, f, Classifier(site, soil), [&](double s, double z) { return sc.At(s, z); }, options.section_step_m);
  const auto xy = [&](double s) {
    const Vec3 p = sc.At(s, 0);
    return std::make_pair(p.x, p.y);
  };
  DrawProfiles(doc, f, Profile(f, soil, xy, false), Profile(f, soil, xy, true));
  // Swing axis.
  doc.Line(f.X(0), f.TopPx(), f.X(0), f.TopPx() + f.HeightPx(),
           R"(stroke="#999" stroke-width="0.8" stroke-dasharray="1,3")");
  Points path;
  for (const Vec3& t : sc.teeth_m) AddPoint(path, f.X(sc.S(t)), f.Y(t.z));
  doc.Polyline(path, std::string("fill=\"none\" stroke=\"") + kTeethColour + "\" stroke-width=\"1.2\"");
  for (std::size_t m = 0; m < sc.snaps.size(); ++m) {
    const Snapshot& s = sc.snaps[m];
    const double op = MomentOpacity(m, sc.snaps.size());
    doc.BeginGroup("stroke-opacity=\"" + Num(op) + "\"");
    for (std::size_t l = 0; l < s.spheres.size(); ++l) {
      const bool bucket = l == core::kLinkBucket;
      const std::string style = "stroke=\"" + LinkColour(l) + "\" stroke-width=\"" + (bucket ? "1.4" : "0.7") +
                                "\" fill=\"" + (bucket ? LinkColour(l) : std::string("none")) + "\"" +
                                (bucket ? " fill-opacity=\"0.12\"" : "");
      for (const WorldSphere& w : s.spheres[l]) {
        if (const auto sec = SphereSection(sc, s.heading_rad, w)) {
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
  doc.EndGroup();
  svg::DrawAxes(doc, f, "distance from the swing axis along the arm heading (m)", "height z (m)");
  svg::DrawLegend(doc, kLegendX, kTop, legend, kLegendW);
  DrawMomentList(doc, kLegendX, kTop + 8 + 16 * static_cast<double>(legend.size()) + 22, sc);
  return doc.Finish();
}

std::string PlanViewSvg(const RunTrace& trace, const site::Site& site, const SoilModel& soil,
                        const PictureOptions& options) {
  const Scene sc = BuildScene(trace, soil, options);
  const SoilGrid& g = soil.Grid();
  Bounds2 b;
  b.AddBox(sc.origin_m.x, sc.origin_m.y, 1.0);
  for (const Snapshot& s : sc.snaps) {
    for (const auto& link : s.spheres) {
      for (const WorldSphere& w : link) b.AddBox(w.centre_m.x, w.centre_m.y, w.radius_m);
    }
  }
  for (const Vec3& t : sc.teeth_m) b.Add(t.x, t.y);
  const mesh::Aabb dig = site.DigBounds();
  if (dig.min.x <= dig.max.x && dig.min.y <= dig.max.y) {
    b.Add(dig.min.x, dig.min.y);
    b.Add(dig.max.x, dig.max.y);
  }
  double max_depth = 0;
  for (std::size_t iy = 0; iy < g.ny; ++iy) {
    for (std::size_t ix = 0; ix < g.nx; ++ix) {
      const double d = soil.InitialZ(ix, iy) - soil.Z(ix, iy);
      if (d > 1e-3) b.AddBox(g.CentreX(ix), g.CentreY(iy), g.cell_m);
      max_depth = std::max(max_depth, d);
    }
  }
  const Range xr{b.x_lo - 1.0, b.x_hi + 1.0}, yr{b.y_lo - 1.0, b.y_hi + 1.0};
  const double plot_h = std::clamp(kPlotW * yr.Span() / xr.Span(), 300.0, 760.0);
  const Frame f(xr, yr, kLeft, kTop, kPlotW, plot_h, true);

  std::vector<LegendEntry> legend = {
      {LegendEntry::Kind::kFill, kStencilColour, "stencil footprint", 0.5},
      {LegendEntry::Kind::kFill, kOtherColour, "other obstacles", 0.8},
      {LegendEntry::Kind::kDashed, kDigOutlineColour, "dig area (bounds)", 1},
      {LegendEntry::Kind::kLine, kTeethColour, "teeth path", 1},
      {LegendEntry::Kind::kDashed, "#555555", "side view section", 1},
  };
  for (std::size_t l = 0; l < trace.link_spheres.size(); ++l) {
    legend.push_back({LegendEntry::Kind::kCircle, LinkColour(l),
                      LinkName(trace, l) + (l == core::kLinkBucket ? " spheres (every moment)" : " spheres (moment 1)"),
                      1});
  }
  constexpr int kLevels = 8;
  const double page_h = PageHeight(plot_h, legend.size() + kLevels + 2, sc.snaps.size());
  const std::string title =
      (trace.scenario_name.empty() ? std::string("run") : trace.scenario_name) + ": plan view, soil cut depth";
  Document doc(kPageW, page_h, title);
  doc.Title(title);
  doc.ClipToFrame("plot", f);
  doc.BeginGroup("clip-path=\"url(#plot)\"");

  // Obstacle footprints: their triangles projected on x-y.
  for (const auto& o : site.obstacles) {
    const bool stencil = o->IsStencil();
    // One path per obstacle, filled once (nonzero rule over consistently
    // oriented triangles), so overlapping faces do not darken or cancel.
    const std::string style = stencil
                                  ? std::string("fill=\"") + kStencilColour + "\" fill-opacity=\"0.5\" stroke=\"none\""
                                  : std::string("fill=\"") + kOtherColour + "\" fill-opacity=\"0.8\" stroke=\"none\"";
    const std::vector<mesh::Triangle> tris = o->Triangulate();
    svg::PathBuilder pb;
    if (tris.size() > kMaxTrianglesDrawn || tris.empty()) {
      const mesh::Aabb a = o->Bounds();
      const double x0 = std::clamp(a.min.x, xr.lo - 1e3, xr.hi + 1e3),
                   x1 = std::clamp(a.max.x, xr.lo - 1e3, xr.hi + 1e3);
      const double y0 = std::clamp(a.min.y, yr.lo - 1e3, yr.hi + 1e3),
                   y1 = std::clamp(a.max.y, yr.lo - 1e3, yr.hi + 1e3);
      if (std::isfinite(x0) && std::isfinite(x1) && std::isfinite(y0) && std::isfinite(y1)) {
        doc.Rect(f.X(x0), f.Y(y1), f.Length(x1 - x0), f.Length(y1 - y0), style);
      }
      continue;
    }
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

  // The stencils' dig area (its bounding box), for orientation.
  if (dig.min.x <= dig.max.x && dig.min.y <= dig.max.y) {
    doc.Rect(f.X(dig.min.x), f.Y(dig.max.y), f.Length(dig.max.x - dig.min.x), f.Length(dig.max.y - dig.min.y),
             std::string("fill=\"none\" stroke=\"") + kDigOutlineColour +
                 "\" stroke-width=\"1.2\" stroke-dasharray=\"5,3\"");
  }

  // Spheres under the cut map, thin: the whole machine at the first moment,
  // the bucket at every moment.
  for (std::size_t m = 0; m < sc.snaps.size(); ++m) {
    const Snapshot& s = sc.snaps[m];
    for (std::size_t l = 0; l < s.spheres.size(); ++l) {
      const bool bucket = l == core::kLinkBucket;
      if (!bucket && m != 0) continue;
      const double op = bucket ? MomentOpacity(m, sc.snaps.size()) : 0.8;
      doc.BeginGroup("fill=\"none\" stroke=\"" + LinkColour(l) + "\" stroke-width=\"0.6\" stroke-opacity=\"" + Num(op) +
                     "\"");
      for (const WorldSphere& w : s.spheres[l]) {
        doc.Circle(f.X(w.centre_m.x), f.Y(w.centre_m.y), std::max(0.3, f.Length(w.radius_m)), "");
      }
      doc.EndGroup();
    }
  }

  // Cut depth: one rectangle per run of cells at the same level.
  const auto level = [&](double d) {
    if (d <= 1e-3 || max_depth <= 0) return -1;
    return std::min(kLevels - 1, static_cast<int>(d / max_depth * kLevels));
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
                 "fill=\"" + svg::RampColour((run + 0.5) / kLevels) + "\"");
      }
      run = lv;
      start = ix;
    }
  }
  doc.EndGroup();

  // The side view's section line, from the swing axis along its heading.
  const double reach = std::max(std::hypot(xr.Span(), yr.Span()), 1.0);
  doc.Line(f.X(sc.origin_m.x), f.Y(sc.origin_m.y), f.X(sc.origin_m.x + reach * std::cos(sc.heading_rad)),
           f.Y(sc.origin_m.y + reach * std::sin(sc.heading_rad)),
           R"(stroke="#555555" stroke-width="1" stroke-dasharray="6,4")");
  doc.Line(f.X(sc.origin_m.x) - 6, f.Y(sc.origin_m.y), f.X(sc.origin_m.x) + 6, f.Y(sc.origin_m.y),
           R"(stroke="#000" stroke-width="1.2")");
  doc.Line(f.X(sc.origin_m.x), f.Y(sc.origin_m.y) - 6, f.X(sc.origin_m.x), f.Y(sc.origin_m.y) + 6,
           R"(stroke="#000" stroke-width="1.2")");
  doc.Text(f.X(sc.origin_m.x) + 8, f.Y(sc.origin_m.y) + 14, "swing axis", 10);

  Points path;
  for (const Vec3& t : sc.teeth_m) AddPoint(path, f.X(t.x), f.Y(t.y));
  doc.Polyline(path, std::string("fill=\"none\" stroke=\"") + kTeethColour + "\" stroke-width=\"1.2\"");
  for (std::size_t m = 0; m < sc.snaps.size(); ++m) {
    const Snapshot& s = sc.snaps[m];
    doc.Text(f.X(s.teeth_m.x) + 4, f.Y(s.teeth_m.y) - 4, std::to_string(m + 1), 11, "start", "font-weight=\"bold\"");
  }
  doc.EndGroup();
  svg::DrawAxes(doc, f, "x (m)", "y (m)");
  svg::DrawLegend(doc, kLegendX, kTop, legend, kLegendW);
  // Colour bar for the cut depth.
  double y = kTop + 8 + 16 * static_cast<double>(legend.size()) + 20;
  doc.Text(kLegendX, y, max_depth > 1e-3 ? "cut depth (m):" : "cut depth: no soil was cut", 11, "start",
           "font-weight=\"bold\"");
  if (max_depth > 1e-3) {
    for (int k = 0; k < kLevels; ++k) {
      const double yy = y + 6 + 15 * k;
      doc.Rect(kLegendX, yy, 24, 13,
               "fill=\"" + svg::RampColour((k + 0.5) / kLevels) + "\" stroke=\"#444\" stroke-width=\"0.4\"");
      doc.Text(kLegendX + 30, yy + 10,
               Fmt("%.3f", max_depth * k / kLevels) + " - " + Fmt("%.3f", max_depth * (k + 1) / kLevels), 10);
    }
  }
  y += 6 + 15 * kLevels + 20;
  DrawMomentList(doc, kLegendX, y, sc);
  return doc.Finish();
}

std::string SoilProfilesSvg(const RunTrace& trace, const site::Site& site, const SoilModel& soil,
                            const PictureOptions& options) {
  const Scene sc = BuildScene(trace, soil, options);
  const SoilGrid& g = soil.Grid();
  const double ch = std::cos(sc.heading_rad), sh = std::sin(sc.heading_rad);

  // The deepest cut anywhere: the transverse section goes through it.
  double best = 0;
  Vec3 deepest = sc.teeth_m.front();
  for (const Vec3& t : sc.teeth_m) {
    if (t.z < deepest.z) deepest = t;
  }
  // Prefer cuts over the stencils' dig area: that is where the shape matters.
  const mesh::Aabb dig = site.DigBounds();
  bool best_in_dig = false;
  for (std::size_t iy = 0; iy < g.ny; ++iy) {
    for (std::size_t ix = 0; ix < g.nx; ++ix) {
      const double d = soil.InitialZ(ix, iy) - soil.Z(ix, iy);
      const double x = g.CentreX(ix), y = g.CentreY(iy);
      const bool in_dig = x >= dig.min.x && x <= dig.max.x && y >= dig.min.y && y <= dig.max.y;
      if (d <= 1e-3 || (best_in_dig && !in_dig)) continue;
      if (d > best || (in_dig && !best_in_dig)) {
        best = d;
        best_in_dig = in_dig;
        deepest = {x, y, soil.Z(ix, iy)};
      }
    }
  }
  const bool cut = best > 1e-3;

  struct Panel {
    std::string title;
    std::string x_label;
    Vec3 start;  // u = 0
    double dir_x, dir_y;
    Range u;
  };
  // Longitudinal: along the arm plane, over the cut (or the teeth path).
  Range ul{kInf, -kInf};
  const Vec3 centre_line = {sc.origin_m.x, sc.origin_m.y, 0};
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
  ul = {ul.lo - 1.0, ul.hi + 1.0};
  // Transverse: across the arm plane through the deepest point.
  const double width = std::max(2.0, soil.EdgeWidthM() + 1.5);
  const std::vector<Panel> panels = {
      {"along the arm plane (heading " + Fmt("%.1f", sc.heading_rad * 180.0 / 3.14159265358979323846) + " deg)",
       "distance from the swing axis (m)", centre_line, ch, sh, ul},
      {std::string("across the arm plane, through the deepest cut") + (best_in_dig ? " in the dig area" : "") +
           " at x = " + Fmt("%.2f", deepest.x) + ", y = " + Fmt("%.2f", deepest.y),
       "lateral offset, positive to the left of the arm (m)",
       {deepest.x, deepest.y, 0},
       -sh,
       ch,
       {-width, width}},
  };

  constexpr double kPanelH = 280, kGap = 90;
  const double page_h = kTop + 2 * kPanelH + kGap + 70;
  const std::string title = (trace.scenario_name.empty() ? std::string("run") : trace.scenario_name) +
                            ": soil before and after" + (cut ? "" : " (no soil was cut)");
  Document doc(kPageW, page_h, title);
  doc.Title(title);
  doc.AddDef(kBeyondPattern);
  const Classifier cls(site, soil);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const Panel& p = panels[k];
    const auto xy = [&](double u) { return std::make_pair(p.start.x + u * p.dir_x, p.start.y + u * p.dir_y); };
    // Vertical range: both profiles along the line, plus some depth below.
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
    if (!(z_lo <= z_hi)) z_lo = z_hi = deepest.z;
    const Range zr{z_lo - 0.5, z_hi + 0.3};
    const double top = kTop + static_cast<double>(k) * (kPanelH + kGap);
    const Frame f(p.u, zr, kLeft, top, kPlotW, kPanelH, false);
    doc.Text(kLeft, top - 8, p.title + Fmt(" (vertical exaggeration x%.1f)", f.ScaleY() / f.ScaleX()), 12, "start");
    const std::string clip = "panel" + std::to_string(k);
    doc.ClipToFrame(clip, f);
    doc.BeginGroup("clip-path=\"url(#" + clip + ")\"");
    DrawSectionFill(
        doc, f, cls,
        [&](double u, double z) {
          return Vec3{p.start.x + u * p.dir_x, p.start.y + u * p.dir_y, z};
        },
        options.section_step_m > 0 ? options.section_step_m : std::max(p.u.Span(), 0.0) / 300.0);
    DrawProfiles(doc, f, Profile(f, soil, xy, false), Profile(f, soil, xy, true));
    doc.EndGroup();
    svg::DrawAxes(doc, f, p.x_label, "z (m)");
  }
  svg::DrawLegend(doc, kLegendX, kTop, RegionLegend(), kLegendW);
  return doc.Finish();
}

std::vector<std::string> WritePictures(const RunTrace& trace, const site::Site& site, const SoilModel& soil,
                                       const std::string& out_dir, const PictureOptions& options) {
  ValidateTrace(trace);
  // Render everything first: a failure leaves no partial set behind.
  const std::vector<std::pair<std::string, std::string>> files = {
      {"side_view.svg", SideViewSvg(trace, site, soil, options)},
      {"plan_view.svg", PlanViewSvg(trace, site, soil, options)},
      {"soil_profiles.svg", SoilProfilesSvg(trace, site, soil, options)},
  };
  std::error_code ec;
  std::filesystem::create_directories(out_dir.empty() ? "." : out_dir, ec);
  if (ec) throw ToolError(out_dir, "", "cannot create the output directory: " + ec.message());
  std::vector<std::string> written;
  for (const auto& [name, text] : files) {
    const std::string path =
        (std::filesystem::path(out_dir.empty() ? "." : out_dir) / (options.file_prefix + name)).string();
    WriteFileAtomically(path, text);
    written.push_back(path);
  }
  return written;
}

}  // namespace tools::sim
