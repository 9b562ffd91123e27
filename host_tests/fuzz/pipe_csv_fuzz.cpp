// Buried pipes as CSV (tools::site::ParsePipeCsv): every accepted run has
// two finite points at least and a radius in range.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "tools/site/pipe_files.hpp"

namespace {

const tools::Vec3 kSurveyOrigin{512345.5, 5398765.25, 231.0};
constexpr double kDefaultRadiusM = 0.1;
constexpr double kMemoryBudgetBytes = 64e6;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::Text(data, size);
  fuzz::AcceptsOrRefuses([&] {
    for (const auto& run :
         tools::site::ParsePipeCsv(text, "fuzz.csv", kDefaultRadiusM, kSurveyOrigin, kMemoryBudgetBytes)) {
      fuzz::Require(run.points.size() >= 2, "an accepted pipe has two points at least");
      for (const tools::Vec3& p : run.points) {
        fuzz::Require(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z), "accepted points are finite");
      }
      fuzz::Require(run.radius_m >= tools::site::kMinPipeRadiusM && run.radius_m <= tools::site::kMaxPipeRadiusM,
                    "accepted radii are in range");
    }
  });
  return 0;
}
