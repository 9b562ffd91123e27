// XYZ point clouds (tools::site::ParseXyzPoints).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "tools/site/grid_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::Text(data, size);
  fuzz::AcceptsOrRefuses([&] {
    for (const tools::Vec3& p : tools::site::ParseXyzPoints(text, "fuzz.xyz")) {
      fuzz::Require(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z), "accepted points are finite");
    }
  });
  return 0;
}
