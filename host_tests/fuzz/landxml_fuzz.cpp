// LandXML (pugixml underneath): TIN design surfaces and pipe networks, read
// from the same text. Every accepted face indexes an accepted vertex, and
// every accepted pipe has at least two finite points and a bounded radius.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "tools/site/landxml_files.hpp"
#include "tools/site/pipe_files.hpp"

namespace {

const tools::Vec3 kSurveyOrigin{512345.5, 5398765.25, 231.0};
constexpr double kMemoryBudgetBytes = 64e6;

bool Finite(const tools::Vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::Text(data, size);
  fuzz::AcceptsOrRefuses([&] {
    const auto s = tools::site::ParseLandXmlSurface(text, "fuzz.xml", "", kSurveyOrigin, kMemoryBudgetBytes);
    for (const tools::Vec3& v : s.tin.vertices) fuzz::Require(Finite(v), "accepted vertices are finite");
    for (const auto& f : s.tin.faces) {
      for (std::uint32_t i : f) fuzz::Require(i < s.tin.vertices.size(), "accepted faces index accepted vertices");
    }
  });
  fuzz::AcceptsOrRefuses([&] {
    for (const auto& run : tools::site::ParseLandXmlPipes(text, "fuzz.xml", kSurveyOrigin, kMemoryBudgetBytes)) {
      fuzz::Require(run.points.size() >= 2, "an accepted pipe has two points at least");
      for (const tools::Vec3& p : run.points) fuzz::Require(Finite(p), "accepted pipe points are finite");
      fuzz::Require(run.radius_m >= tools::site::kMinPipeRadiusM && run.radius_m <= tools::site::kMaxPipeRadiusM,
                    "accepted radii are in range");
    }
  });
  return 0;
}
