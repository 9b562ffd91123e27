#include "tools/sim/picture_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/kinematics/excavator_kinematics.hpp"

namespace tools::sim::picture {
namespace {

const char* const kLinkColours[] = {"#6b6b6b", "#1f77b4", "#2ca02c", "#9467bd", "#d62728"};

}  // namespace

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

double Scene::S(const Vec3& p) const {
  return (p.x - origin_m.x) * std::cos(heading_rad) + (p.y - origin_m.y) * std::sin(heading_rad);
}

Vec3 Scene::At(double s, double z) const {
  return {origin_m.x + s * std::cos(heading_rad), origin_m.y + s * std::sin(heading_rad), z};
}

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

std::string RunName(const RunTrace& trace) {
  return trace.scenario_name.empty() ? std::string("run") : trace.scenario_name;
}

std::optional<std::tuple<double, double, double>> SphereSection(const Scene& sc, double heading, const WorldSphere& w) {
  const double dx = w.centre_m.x - sc.origin_m.x, dy = w.centre_m.y - sc.origin_m.y;
  const double s = dx * std::cos(heading) + dy * std::sin(heading);
  const double d = -dx * std::sin(heading) + dy * std::cos(heading);
  if (std::fabs(d) >= w.radius_m) return std::nullopt;
  return std::make_tuple(s, w.centre_m.z, std::sqrt(w.radius_m * w.radius_m - d * d));
}

void Bounds2::Add(double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) return;
  x_lo = std::min(x_lo, x);
  x_hi = std::max(x_hi, x);
  y_lo = std::min(y_lo, y);
  y_hi = std::max(y_hi, y);
}

void Bounds2::AddBox(double x, double y, double r) {
  Add(x - r, y - r);
  Add(x + r, y + r);
}

std::vector<svg::LegendEntry> RegionLegend() {
  using svg::LegendEntry;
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

void DrawMomentList(svg::Document& doc, double x, double y, const Scene& sc) {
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

}  // namespace tools::sim::picture
