// LAS point clouds (tools::site::ParseLas), in survey coordinates: every
// point it accepts is finite and lies in the local range once shifted.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz_support.hpp"
#include "tools/site/las_files.hpp"

namespace {

// The reference survey site's origin (tools/reference/sites/survey).
const tools::Vec3 kSurveyOrigin{512345.5, 5398765.25, 231.0};
constexpr double kMemoryBudgetBytes = 64e6;  // below libFuzzer's malloc limit
constexpr double kLocalRangeM = 10000;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);
  fuzz::AcceptsOrRefuses([&] {
    const auto cloud = tools::site::ParseLas(bytes, "fuzz.las", kMemoryBudgetBytes, kSurveyOrigin);
    fuzz::Require(cloud.version_minor >= 2 && cloud.version_minor <= 4, "accepted versions are 1.2 to 1.4");
    fuzz::Require(cloud.point_format >= 0 && cloud.point_format <= 10, "accepted point formats are 0 to 10");
    for (const tools::Vec3& p : cloud.points) {
      fuzz::Require(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z), "accepted points are finite");
      fuzz::Require(std::fabs(p.x) <= kLocalRangeM && std::fabs(p.y) <= kLocalRangeM && std::fabs(p.z) <= kLocalRangeM,
                    "accepted points lie in the local range");
    }
  });
  return 0;
}
