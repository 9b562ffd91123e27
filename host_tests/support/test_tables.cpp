#include "test_tables.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "core/fixed/angle.hpp"
#include "tools/common/synthetic_excavator.hpp"

namespace test_support {
namespace {

std::int32_t Um(double m) { return static_cast<std::int32_t>(std::lround(m * 1e6)); }

void Row(std::vector<core::SphereUm>& out, double x0, double x1, double z, double r, int n) {
  for (int i = 0; i < n; ++i) {
    const double x = n == 1 ? x0 : x0 + (x1 - x0) * i / (n - 1);
    out.push_back({{Um(x), 0, Um(z)}, Um(r)});
  }
}

}  // namespace

core::ExcavatorParams TestExcavatorParams() { return tools::SyntheticExcavatorParams(); }

std::vector<std::uint8_t> BuildCodes(const MapSpec& s, const DistanceFn& distance) {
  std::vector<std::uint8_t> codes(static_cast<std::size_t>(s.n[0]) * static_cast<std::size_t>(s.n[1]) *
                                  static_cast<std::size_t>(s.n[2]));
  const std::int64_t rho = Um(s.voxel_m);
  const std::int64_t half = rho / 2;
  std::size_t idx = 0;
  for (int k = 0; k < s.n[2]; ++k) {
    for (int j = 0; j < s.n[1]; ++j) {
      for (int i = 0; i < s.n[0]; ++i, ++idx) {
        // The documented voxel centre, in µm, as the core computes it.
        const double x = static_cast<double>(Um(s.origin_m[0]) + i * rho + half) * 1e-6;
        const double y = static_cast<double>(Um(s.origin_m[1]) + j * rho + half) * 1e-6;
        const double z = static_cast<double>(Um(s.origin_m[2]) + k * rho + half) * 1e-6;
        const double d = std::max(0.0, distance(x, y, z));
        // Subtract 1 µm before flooring: guards against the double rounding up.
        const double code = std::floor((d - 1e-6) / s.step_m);
        codes[idx] = static_cast<std::uint8_t>(std::clamp(code, 0.0, 255.0));
      }
    }
  }
  return codes;
}

tools::ImageContents TestContents(const MapSpec& s, const DistanceFn& distance) {
  tools::ImageContents c;
  c.machine_id = kTestMachineId;
  c.machine_name = "test-excavator";
  c.site_id = 7;
  c.geometry = {static_cast<std::uint16_t>(s.n[0]),
                static_cast<std::uint16_t>(s.n[1]),
                static_cast<std::uint16_t>(s.n[2]),
                {Um(s.origin_m[0]), Um(s.origin_m[1]), Um(s.origin_m[2])},
                Um(s.voxel_m),
                Um(s.step_m)};
  c.codes = BuildCodes(s, distance);
  c.kinematics = TestExcavatorParams();
  c.suggested_k_um = Um(0.1);
  tools::ImageLink tracks{"tracks", core::LinkMode::kSticky, {}};
  Row(tracks.spheres, -2.0, 2.0, 0.5, 0.6, 5);
  tools::ImageLink house{"house", core::LinkMode::kSticky, {}};
  Row(house.spheres, -1.5, 1.5, 0.6, 0.9, 4);
  tools::ImageLink boom{"boom", core::LinkMode::kSticky, {}};
  Row(boom.spheres, 0.0, 5.7, 0.0, 0.4, 12);
  tools::ImageLink stick{"stick", core::LinkMode::kSticky, {}};
  Row(stick.spheres, 0.0, 2.9, 0.0, 0.25, 8);
  tools::ImageLink bucket{"bucket", core::LinkMode::kSlippery, {}};
  for (double y : {-0.5, 0.0, 0.5}) {
    for (int i = 0; i < 4; ++i) bucket.spheres.push_back({{Um(0.3 + 0.4 * i), Um(y), Um(-0.1)}, Um(0.3)});
  }
  c.links = {tracks, house, boom, stick, bucket};
  return c;
}

TestTables MakeTables(const tools::ImageContents& contents) {
  const std::vector<std::uint8_t> bytes = tools::BuildTablesImage(contents);
  TestTables t;
  t.bytes = bytes.size();
  t.storage.assign((bytes.size() + 3) / 4, 0);
  std::memcpy(t.storage.data(), bytes.data(), bytes.size());
  core::ImageFault fault{};
  if (core::ParseTablesImage(t.data(), t.bytes, kTestMachineId, t.view, fault) != core::Status::kOk) {
    throw std::runtime_error(std::string("test tables rejected: ") + core::ImageFaultName(fault));
  }
  return t;
}

DistanceFn CornerStencil(double x_wall, double z_floor, double x_start) {
  return [=](double x, double y, double z) {
    (void)y;
    // Solid: the floor slab z < z_floor for x >= x_start, and x > x_wall.
    const double dx_floor = x < x_start ? x_start - x : 0.0;
    const double dz_floor = z > z_floor ? z - z_floor : 0.0;
    const double d_floor = std::hypot(dx_floor, dz_floor);
    const double d_wall = x > x_wall ? 0.0 : x_wall - x;
    return std::min(d_floor, d_wall);
  };
}

}  // namespace test_support
