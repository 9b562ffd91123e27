#include "tools/sim/shape_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace tools::sim {
namespace {

constexpr double kScanStepM = 0.01;
constexpr double kScanDepthM = 6.0;

double StencilDistance(const site::Site& site, const Vec3& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& o : site.obstacles) {
    if (o->IsStencil()) d = std::min(d, o->Distance(p));
  }
  return d;
}

}  // namespace

ShapeMetrics ComputeShapeMetrics(const RunTrace& trace, const site::Site& site, const SoilModel& soil) {
  ShapeMetrics m;
  m.tolerance_m = trace.k_m + std::sqrt(3.0) * trace.voxel_m + trace.code_step_m + trace.sphere_beta_m;
  const SoilGrid& g = soil.Grid();
  std::vector<double> residuals;
  for (std::size_t iy = 0; iy < g.ny; ++iy) {
    for (std::size_t ix = 0; ix < g.nx; ++ix) {
      const double z = soil.Z(ix, iy);
      if (soil.InitialZ(ix, iy) - z <= 0.01) continue;
      const double x = g.CentreX(ix), y = g.CentreY(iy);
      if (!site.InDigVolume({x, y, z + 1e-3})) continue;
      // The stencil's surface below this column: the first solid point.
      for (double d = 0; d <= kScanDepthM; d += kScanStepM) {
        if (site.InsideStencilSolid({x, y, z - d})) {
          residuals.push_back(d);
          break;
        }
      }
    }
  }
  m.cut_cells = residuals.size();
  if (!residuals.empty()) {
    std::sort(residuals.begin(), residuals.end());
    double sum = 0;
    for (double r : residuals) sum += r;
    m.residual_mean_m = sum / static_cast<double>(residuals.size());
    m.residual_median_m = residuals[residuals.size() / 2];
    m.residual_p90_m = residuals[static_cast<std::size_t>(0.9 * static_cast<double>(residuals.size() - 1))];
    m.residual_max_m = residuals.back();
  }
  double sum = 0;
  std::vector<double> offsets;
  m.contact_offset_min_m = std::numeric_limits<double>::infinity();
  for (const TraceSample& s : trace.samples) {
    if (!core::IsSlide(s.telemetry.outcome)) continue;
    const double d = StencilDistance(site, s.teeth_m);
    if (!std::isfinite(d)) continue;
    ++m.contact_samples;
    offsets.push_back(d);
    sum += d;
    m.contact_offset_min_m = std::min(m.contact_offset_min_m, d);
    m.contact_offset_max_m = std::max(m.contact_offset_max_m, d);
  }
  if (m.contact_samples == 0) m.contact_offset_min_m = 0;
  if (!offsets.empty()) {
    std::sort(offsets.begin(), offsets.end());
    m.contact_offset_p90_m = offsets[static_cast<std::size_t>(0.9 * static_cast<double>(offsets.size() - 1))];
    m.contact_offset_median_m = offsets[offsets.size() / 2];
  }
  m.contact_offset_mean_m = m.contact_samples ? sum / static_cast<double>(m.contact_samples) : 0;
  return m;
}

}  // namespace tools::sim
