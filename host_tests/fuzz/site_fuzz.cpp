// The site JSON (tools::site::ParseSite), then map generation on every site
// it accepts. Data files resolve against host_tests/fuzz/data (shed.stl,
// heap.asc, ground.asc, scan.xyz). The map is coarsened until it needs at
// most kMapBudgetBytes, so one input runs in milliseconds: the parser and the
// generator see every value, only the voxel count is bounded.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "tools/site/site.hpp"

namespace {

constexpr double kMapBudgetBytes = 16.0 * 1024;
constexpr int kMaxCoarsenings = 64;  // 1.5^64 ρ: beyond any grid the core accepts

void GenerateSmallMap(const tools::site::Site& site) {
  double voxel_m = site.grid.voxel_m;
  for (int i = 0; i < kMaxCoarsenings && tools::site::EstimateMapBytes(site, voxel_m) > kMapBudgetBytes; ++i) {
    voxel_m *= 1.5;
  }
  if (!(tools::site::EstimateMapBytes(site, voxel_m) <= kMapBudgetBytes)) return;
  tools::site::MapOptions options;
  options.memory_budget_bytes = 4 * kMapBudgetBytes;
  options.threads = 1;
  options.slack_samples = 16;
  options.voxel_override_m = voxel_m == site.grid.voxel_m ? 0 : voxel_m;
  const tools::site::SiteMap map = tools::site::GenerateSiteMap(site, options);
  const auto& g = map.geometry;
  fuzz::Require(map.codes.size() == std::size_t{g.nx} * g.ny * g.nz, "one code per voxel");
  fuzz::Require(map.worst_slack_m >= 0 || map.slack_checked == 0, "codes never exceed the exact distance");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::Text(data, size);
  fuzz::AcceptsOrRefuses([&] {
    const tools::site::Site site = tools::site::ParseSite(text, "fuzz-site.json", STICKSLIP_FUZZ_DATA_DIR);
    GenerateSmallMap(site);
  });
  return 0;
}
