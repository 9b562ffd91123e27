// What the three pictures of a run (pictures.hpp) share: the page layout and
// colours, the scene (swing axis, section heading, machine snapshots, teeth
// path), the legend's regions and the moment list.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "tools/sim/pictures.hpp"
#include "tools/sim/svg.hpp"

namespace tools::sim::picture {

using Points = std::vector<std::pair<double, double>>;

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// Page layout (pixels): plot on the left, legend on the right.
inline constexpr double kLeft = 80, kTop = 50, kPlotW = 760, kLegendW = 250;
inline constexpr double kLegendX = kLeft + kPlotW + 25;
inline constexpr double kPageW = kLegendX + kLegendW + 15;

// Opaque pastel fills: sampled sections are drawn as abutting rectangles,
// and translucent ones would darken where they overlap.
inline constexpr const char* kStencilColour = "#9dbbe6";
inline constexpr const char* kOtherColour = "#b4b4b4";
inline constexpr const char* kTargetColour = "#f2c65a";     // still to dig
inline constexpr const char* kTargetDugColour = "#fbeecb";  // dug
// Stencil solid that was dug: red and black stripes, unlike anything else.
inline constexpr const char* kBeyondFill = "url(#beyond)";
inline constexpr const char* kBeyondPattern =
    "<pattern id=\"beyond\" width=\"8\" height=\"8\" patternUnits=\"userSpaceOnUse\" "
    "patternTransform=\"rotate(45)\"><rect width=\"8\" height=\"8\" fill=\"#ff1a1a\"/>"
    "<rect width=\"3\" height=\"8\" fill=\"#000000\"/></pattern>";
inline constexpr const char* kDigOutlineColour = "#d08000";
inline constexpr const char* kInitialSoilColour = "#8b5a2b";
inline constexpr const char* kFinalSoilColour = "#111111";
inline constexpr const char* kTeethColour = "#e6007e";

// printf of one number.
std::string Fmt(const char* fmt, double v);

std::string LinkColour(std::size_t l);
std::string LinkName(const RunTrace& trace, std::size_t l);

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

  double S(const Vec3& p) const;
  Vec3 At(double s, double z) const;
};

// Validates the trace (ToolError) and takes the section plane and moments.
Scene BuildScene(const RunTrace& trace, const SoilModel& soil, const PictureOptions& options);

// The scenario's name, or "run".
std::string RunName(const RunTrace& trace);

// Sphere section by the vertical plane through the swing axis at `heading`:
// (s, z, radius) or nothing when the sphere misses the plane.
std::optional<std::tuple<double, double, double>> SphereSection(const Scene& sc, double heading, const WorldSphere& w);

// A picture's window: the box of the finite points added.
struct Bounds2 {
  double x_lo = kInf, x_hi = -kInf, y_lo = kInf, y_hi = -kInf;
  void Add(double x, double y);
  void AddBox(double x, double y, double r);
  bool Valid() const { return x_lo <= x_hi && y_lo <= y_hi; }
};

// The section fills and soil lines, as the legend names them.
std::vector<svg::LegendEntry> RegionLegend();

// Later moments drawn more opaque.
double MomentOpacity(std::size_t i, std::size_t n);

// The list of moments under the legend.
void DrawMomentList(svg::Document& doc, double x, double y, const Scene& sc);

// Tall enough for the plot and for the legend with extra text rows.
double PageHeight(double plot_h, std::size_t legend_rows, std::size_t extra_rows);

}  // namespace tools::sim::picture
