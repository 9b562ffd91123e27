#include "tools/tables_cli/slices.hpp"

#include <algorithm>
#include <cstdio>

namespace tools::tables_cli {

Slice ExtractSlice(const core::VoxelMapView& map, int axis, std::size_t index) {
  const core::VoxelGridGeometry& g = map.geometry();
  const std::size_t dims[3] = {g.nx, g.ny, g.nz};
  const double origin[3] = {g.origin_um.x * 1e-6, g.origin_um.y * 1e-6, g.origin_um.z * 1e-6};
  // Picture axes: z-slices show x right, y up; x- and y-slices show z up.
  const int h = axis == 0 ? 1 : 0;
  const int v = axis == 2 ? 1 : 2;
  Slice s;
  s.axis = axis;
  s.index = index;
  s.rho_m = g.voxel_um * 1e-6;
  s.delta_m = g.code_step_um * 1e-6;
  s.coord_m = origin[axis] + (static_cast<double>(index) + 0.5) * s.rho_m;
  s.width = dims[h];
  s.height = dims[v];
  s.h_axis = "xyz"[h];
  s.v_axis = "xyz"[v];
  s.h0_m = origin[h];
  s.v0_m = origin[v];
  s.codes.resize(s.width * s.height);
  for (std::size_t row = 0; row < s.height; ++row) {
    const std::size_t vi = s.height - 1 - row;
    for (std::size_t col = 0; col < s.width; ++col) {
      std::uint32_t idx[3];
      idx[axis] = static_cast<std::uint32_t>(index);
      idx[h] = static_cast<std::uint32_t>(col);
      idx[v] = static_cast<std::uint32_t>(vi);
      s.codes[row * s.width + col] = map.CodeAt({idx[0], idx[1], idx[2]});
    }
  }
  return s;
}

std::string SliceStem(int axis, std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "slice_%c_%03zu", "xyz"[axis], index);
  return name;
}

std::string SliceToPgm(const Slice& s) {
  char header[256];
  std::snprintf(header, sizeof header,
                "P5\n# stickslip distance map, %c = %.3f m (index %zu); grey = code, 0 black = obstacle, "
                "255 white = %.2f m or more\n%zu %zu\n255\n",
                "xyz"[s.axis], s.coord_m, s.index, 255 * s.delta_m, s.width, s.height);
  std::string out(header);
  out.append(s.codes.begin(), s.codes.end());
  return out;
}

std::string SliceToSvg(const Slice& s) {
  const std::size_t px = std::max<std::size_t>(1, 800 / std::max<std::size_t>(1, std::max(s.width, s.height)));
  const std::size_t w = s.width * px, h = s.height * px;
  const std::size_t margin_top = 28, margin_bottom = 24;
  std::string out;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%zu\" height=\"%zu\" viewBox=\"0 0 %zu %zu\" "
                "shape-rendering=\"crispEdges\" font-family=\"sans-serif\" font-size=\"13\">\n"
                "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n"
                "<text x=\"4\" y=\"18\">distance map slice %c = %.3f m (index %zu): grey = distance (white &gt;= "
                "%.2f m), red = obstacle (code 0)</text>\n<g transform=\"translate(0 %zu)\">\n",
                w, h + margin_top + margin_bottom, w, h + margin_top + margin_bottom, "xyz"[s.axis], s.coord_m, s.index,
                255 * s.delta_m, margin_top);
  out += buf;
  for (std::size_t row = 0; row < s.height; ++row) {
    std::size_t col = 0;
    while (col < s.width) {
      const std::uint8_t c = s.codes[row * s.width + col];
      std::size_t end = col + 1;
      while (end < s.width && s.codes[row * s.width + end] == c) ++end;
      if (c == 0) {
        std::snprintf(buf, sizeof buf, "<rect x=\"%zu\" y=\"%zu\" width=\"%zu\" height=\"%zu\" fill=\"#b02020\"/>\n",
                      col * px, row * px, (end - col) * px, px);
      } else {
        std::snprintf(buf, sizeof buf,
                      "<rect x=\"%zu\" y=\"%zu\" width=\"%zu\" height=\"%zu\" fill=\"rgb(%u,%u,%u)\"/>\n", col * px,
                      row * px, (end - col) * px, px, c, c, c);
      }
      out += buf;
      col = end;
    }
  }
  std::snprintf(buf, sizeof buf,
                "</g>\n<text x=\"4\" y=\"%zu\">%c right from %.2f m, %c up from %.2f m, %.3f m a voxel</text>\n"
                "</svg>\n",
                h + margin_top + 18, s.h_axis, s.h0_m, s.v_axis, s.v0_m, s.rho_m);
  out += buf;
  return out;
}

}  // namespace tools::tables_cli
