// Synthetic tables for tests: a small excavator (a handful of spheres per
// link, the reference machine's proportions) and a voxel map built from
// exact distances to analytic obstacles.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "core/kinematics/excavator_params.hpp"
#include "core/tables/tables_view.hpp"
#include "tools/tables/image_writer.hpp"

namespace test_support {

inline constexpr std::uint32_t kTestMachineId = 0x5E57AB1Eu;

core::ExcavatorParams TestExcavatorParams();

// Exact distance (m) from a point (m) to the obstacles; 0 inside.
using DistanceFn = std::function<double(double x, double y, double z)>;

struct MapSpec {
  double origin_m[3] = {-10, -10, -5};
  int n[3] = {134, 134, 94};  // 20 x 20 x 14 m at 15 cm
  double voxel_m = 0.15;
  double step_m = 0.016;
};

// codes = floor(exact distance at voxel centre / δ), saturated at 255.
std::vector<std::uint8_t> BuildCodes(const MapSpec& spec, const DistanceFn& distance);

tools::ImageContents TestContents(const MapSpec& spec, const DistanceFn& distance);

// Image bytes in 4-byte aligned storage, and a parsed view into them.
struct TestTables {
  std::vector<std::uint32_t> storage;
  std::size_t bytes = 0;
  core::TablesView view{};
  const std::uint8_t* data() const { return reinterpret_cast<const std::uint8_t*>(storage.data()); }
  std::vector<std::uint8_t> Bytes() const { return {data(), data() + bytes}; }
};

TestTables MakeTables(const tools::ImageContents& contents);

// A corner stencil in front of the machine: floor below z_floor for x in
// [x_start, x_wall], and the region beyond the wall x > x_wall.
DistanceFn CornerStencil(double x_wall, double z_floor, double x_start);

}  // namespace test_support
