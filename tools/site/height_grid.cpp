// The triangulated surface through regular grid samples, shared by
// heightfield obstacles and the soil.
#include "tools/site/obstacles.hpp"

#include <algorithm>

namespace tools::site {
namespace {

// The triangulated surface through grid samples: each cell split along
// its south-west to north-east diagonal; clamped to the edges outside.
template <typename SampleFn>
double InterpolateGrid(SampleFn sample, std::size_t cols, std::size_t rows, double x0, double y0, double cell, double x,
                       double y) {
  if (cols < 2 || rows < 2) return sample(0, 0);
  const double u = std::clamp((x - x0) / cell, 0.0, static_cast<double>(cols - 1));
  const double v = std::clamp((y - y0) / cell, 0.0, static_cast<double>(rows - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(u), cols - 2);
  const std::size_t j = std::min(static_cast<std::size_t>(v), rows - 2);
  const double fu = u - static_cast<double>(i), fv = v - static_cast<double>(j);
  const double h00 = sample(i, j), h10 = sample(i + 1, j), h11 = sample(i + 1, j + 1), h01 = sample(i, j + 1);
  if (fu >= fv) return h00 + fu * (h10 - h00) + fv * (h11 - h10);
  return h00 + fv * (h01 - h00) + fu * (h11 - h01);
}

}  // namespace

double HeightGrid::Height(double x, double y) const {
  return InterpolateGrid([this](std::size_t c, std::size_t r) { return Sample(c, r); }, cols, rows, x0, y0, cell, x, y);
}

double HeightGrid::MinHeight() const { return *std::min_element(heights.begin(), heights.end()); }
double HeightGrid::MaxHeight() const { return *std::max_element(heights.begin(), heights.end()); }

double Soil::SurfaceZ(double x, double y) const {
  if (heights_m.empty()) return surface_z_m;
  return InterpolateGrid([this](std::size_t c, std::size_t r) { return heights_m[(rows - 1 - r) * cols + c]; }, cols,
                         rows, x0_m, y0_m, cell_m, x, y);
}

}  // namespace tools::site
