// The simulated soil (docs/simulation.md, "Soil model"): a heightfield of
// the initial ground, cut by the bucket as it passes. Two things cut:
//  - the cutting edge: the teeth line, a horizontal segment of the bucket's
//    width centred at the teeth, perpendicular to the arm plane. Between two
//    cycles it sweeps a band; every cell whose centre the band passes over is
//    lowered to the edge's height there, if it was above it;
//  - the bucket body (optional): every bucket sphere lowers the cells under
//    it to the sphere's lower surface, so a vertical plunge, which the edge
//    alone sweeps no area with, still removes the earth the bucket occupies.
// A heightfield has no overhangs: earth above a cut is removed with it.
// Offline only: nothing here feeds back into control.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "core/model/sphere_model.hpp"
#include "tools/common/vec3.hpp"
#include "tools/sim/run_trace.hpp"
#include "tools/site/site.hpp"

namespace tools::sim {

// The cells of the heightfield: nx × ny squares of cell_m, min corner at
// (x0_m, y0_m). A cell's height is the ground height at its centre.
struct SoilGrid {
  double x0_m = 0, y0_m = 0;
  double cell_m = 0.05;
  std::size_t nx = 0, ny = 0;

  double CentreX(std::size_t ix) const { return x0_m + (static_cast<double>(ix) + 0.5) * cell_m; }
  double CentreY(std::size_t iy) const { return y0_m + (static_cast<double>(iy) + 0.5) * cell_m; }
  double CellAreaM2() const { return cell_m * cell_m; }
  std::size_t Index(std::size_t ix, std::size_t iy) const { return iy * nx + ix; }
  // The cell containing (x, y), if it is on the grid.
  std::optional<std::size_t> CellAt(double x_m, double y_m) const;
};

struct SoilOptions {
  double cell_m = 0.05;
  // > 0: the cutting edge's width; 0: measured from the bucket spheres
  // (BucketEdgeWidthM).
  double bucket_width_m = 0;
  // The edge is modelled as a strip this deep along its direction of travel
  // (the lip's thickness, and the rasterisation: a cell is cut when the strip
  // passes over its centre). < 0: one cell.
  double edge_thickness_m = -1;
  bool cut_with_bucket_body = true;
  // The bucket spheres carve each time one of them has moved this far since
  // the last carve (and at the first and last sample). <= 0: a quarter cell.
  double body_carve_step_m = 0;
  // Largest grid accepted, to refuse a site box that would not fit.
  std::size_t max_cells = 40'000'000;
};

class SoilModel {
 public:
  // Covers the site's mapped box in x-y; initial heights from site.soil.
  // Throws ToolError (naming the site file) for a bad cell size, an empty or
  // too large box, or a non-finite ground height.
  explicit SoilModel(const site::Site& site, const SoilOptions& options = {});
  // Any grid and initial surface (tests, other callers).
  SoilModel(const SoilGrid& grid, const std::function<double(double, double)>& initial_z_m,
            const SoilOptions& options = {});

  // Cuts along a whole run: the edge between consecutive samples (true
  // teeth position, lateral direction from the true bucket pose), and the
  // bucket body. Throws ToolError for an empty trace, a trace without a
  // bucket link, or non-finite positions (naming the sample).
  void CutAlong(const RunTrace& trace);

  // The edge sweeps from (teeth0, lateral0) to (teeth1, lateral1): a segment
  // of width_m centred at the teeth along the (unit, horizontal) lateral
  // direction. Large rotations are split into sub-steps.
  void SweepEdge(const Vec3& teeth0_m, const Vec3& lateral0, const Vec3& teeth1_m, const Vec3& lateral1,
                 double width_m);
  // Lowers the cells under the sphere to its lower surface.
  void CarveSphere(const Vec3& centre_m, double radius_m);

  const SoilGrid& Grid() const { return grid_; }
  const std::vector<double>& InitialHeights() const { return initial_; }
  const std::vector<double>& Heights() const { return current_; }
  double InitialZ(std::size_t ix, std::size_t iy) const { return initial_[grid_.Index(ix, iy)]; }
  double Z(std::size_t ix, std::size_t iy) const { return current_[grid_.Index(ix, iy)]; }
  // Heights of the cell containing (x, y); nullopt off the grid.
  std::optional<double> InitialZAt(double x_m, double y_m) const;
  std::optional<double> ZAt(double x_m, double y_m) const;

  double RemovedVolumeM3() const;                     // Σ (initial - current) × cell area
  double CutAreaM2(double min_depth_m = 1e-6) const;  // area of cells lowered by more than min_depth_m
  double MaxCutDepthM() const;
  double EdgeWidthM() const { return edge_width_m_; }  // the width CutAlong used (0 before)
  double EdgeThicknessM() const { return edge_thickness_m_; }
  const SoilOptions& Options() const { return options_; }

 private:
  void Init(const std::function<double(double, double)>& initial_z_m, const std::string& what);
  void SweepParallel(const Vec3& ta, const Vec3& tb, const Vec3& lateral, double half_width);

  SoilGrid grid_;
  SoilOptions options_;
  std::vector<double> initial_;
  std::vector<double> current_;
  double max_z_m_ = 0;  // highest current height: cuts entirely above it do nothing
  double edge_width_m_ = 0;
  double edge_thickness_m_ = 0;
};

// The cutting edge's width: the extent, along the bucket frame's y axis, of
// the teeth line (bucket frame x = bucket_length, z = 0) inside the union of
// the bucket spheres. Throws ToolError if no sphere reaches the teeth line.
double BucketEdgeWidthM(const std::vector<core::SphereUm>& bucket_spheres, std::int32_t bucket_length_um);

// World sphere centres (m) and radii of every link at joints q.
struct WorldSphere {
  Vec3 centre_m;
  double radius_m = 0;
};
std::vector<std::vector<WorldSphere>> PoseSpheres(const RunTrace& trace, const core::JointAngles& q);

// Converts µm / binary angles for the host side.
inline double UmToM(std::int64_t um) { return static_cast<double>(um) * 1e-6; }
double AngleToRad(core::BinaryAngle a);

// Checks what every consumer of a trace relies on: samples present, finite
// teeth positions and period, one sphere list per link. Throws ToolError
// naming the trace (scenario) and the sample.
void ValidateTrace(const RunTrace& trace);

}  // namespace tools::sim
