// stickslip-tables bench-site: the map-generation benchmark
// (time, EDT time, peak memory). One site and resolution per process, so
// the peak RSS belongs to that case alone.
#include <chrono>
#include <cstdio>
#include <thread>

#include <nlohmann/json.hpp>

#include "tools/common/cli_args.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/site/site.hpp"
#include "tools/tables_cli/commands.hpp"

namespace tools::tables_cli {
namespace {

constexpr const char* kHelp =
    "usage: stickslip-tables bench-site --site SITE.json [options]\n"
    "\n"
    "Loads the site, generates its voxel distance map (nothing is written) "
    "and\n"
    "reports the generation time, the EDT time alone, the worst slack and the "
    "peak\n"
    "memory. Output format: docs/table-tools.md, \"bench-site\".\n"
    "\n"
    "options:\n"
    "  --site FILE          site description\n"
    "  --voxel M            use this resolution instead of the file's "
    "grid.voxel\n"
    "  --memory-budget GB   refuse grids needing more working memory (default "
    "2)\n"
    "  --refine-band M      exact refinement only below this EDT bound "
    "(default: all)\n"
    "  --threads N          worker threads (default: all cores)\n"
    "  --json               one JSON object on stdout instead of text\n"
    "  --label NAME         a case name, echoed as \"case\" in the JSON\n"
    "  --quiet              no progress lines on stderr\n"
    "  --help               this text\n";

// What one generation measured, for the report.
struct BenchMeasures {
  std::size_t voxels = 0;
  unsigned threads = 0;
  std::size_t peak_rss_bytes = 0;
  std::size_t rss_before_bytes = 0;
  double load_seconds = 0;  // reading the site and its data files
};

// --json: one line; ordered_json keeps the keys in this order.
void PrintBenchJson(const std::string& label, const site::Site& site, const site::SiteMap& map,
                    const BenchMeasures& measured) {
  const auto& g = map.geometry;
  nlohmann::ordered_json j;
  j["case"] = label;
  j["site"] = site.name;
  j["site_file"] = site.path;
  j["voxel_m"] = g.voxel_um / 1e6;
  j["code_step_m"] = g.code_step_um / 1e6;
  j["dims"] = {g.nx, g.ny, g.nz};
  j["voxels"] = measured.voxels;
  j["padded_voxels"] = map.padded_voxels;
  j["occupied_voxels"] = map.occupied_voxels;
  j["refined_voxels"] = map.refined_voxels;
  j["threads"] = measured.threads;
  j["load_s"] = measured.load_seconds;
  j["total_s"] = map.total_seconds;
  j["raster_s"] = map.raster_seconds;
  j["edt_s"] = map.edt_seconds;
  j["refine_s"] = map.refine_seconds;
  j["bricks_s"] = map.bricks_seconds;
  j["bricks"] = map.brick_voxels;
  j["distinct_bricks"] = map.bricks.BrickCount();
  j["worst_slack_m"] = map.worst_slack_m;
  j["slack_checked"] = map.slack_checked;
  j["working_bytes"] = map.peak_bytes;
  j["peak_rss_bytes"] = measured.peak_rss_bytes;
  j["rss_before_bytes"] = measured.rss_before_bytes;
  std::printf("%s\n", j.dump().c_str());
}

void PrintBenchText(const site::Site& site, const site::SiteMap& map, const BenchMeasures& measured) {
  const auto& g = map.geometry;
  std::printf("site          %s (%s)\n", site.name.c_str(), site.path.c_str());
  std::printf(
      "grid          %u x %u x %u = %zu voxels at rho %.3f m (%zu in "
      "the padded EDT grid)\n",
      g.nx, g.ny, g.nz, measured.voxels, g.voxel_um * 1e-6, map.padded_voxels);
  std::printf("load          %.3f s (the site and its data files)\n", measured.load_seconds);
  std::printf("generation    %.3f s total on %u threads\n", map.total_seconds, measured.threads);
  std::printf("  rasterise   %.3f s (%zu voxels occupied)\n", map.raster_seconds, map.occupied_voxels);
  std::printf("  EDT         %.3f s\n", map.edt_seconds);
  std::printf("  refine      %.3f s (%zu voxels exact)\n", map.refine_seconds, map.refined_voxels);
  std::printf("  bricks      %.3f s (%zu voxels with a fine brick, %u distinct)\n", map.bricks_seconds,
              map.brick_voxels, map.bricks.BrickCount());
  std::printf("worst slack   %.4f m over %zu voxels\n", map.worst_slack_m, map.slack_checked);
  std::printf("memory        %.1f MB working (estimate), peak RSS %.1f MB\n", static_cast<double>(map.peak_bytes) / 1e6,
              static_cast<double>(measured.peak_rss_bytes) / 1e6);
}

}  // namespace

int RunBenchSite(int argc, char** argv) {
  const CliArgs args(argc, argv, 2, {"--site", "--voxel", "--memory-budget", "--refine-band", "--threads", "--label"},
                     {"--json", "--quiet", "--help", "-h"});
  if (args.Flag("--help") || args.Flag("-h")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (!args.positional().empty()) {
    throw ToolError("command line", args.positional()[0], "unexpected argument (see --help)");
  }
  const double memory_budget_bytes = args.Number("--memory-budget", 2.0, 1e-6, 1024) * 1e9;
  const auto load_start = std::chrono::steady_clock::now();
  const site::Site site = site::LoadSite(args.Value("--site"), memory_budget_bytes);  // data files count too
  const double load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count();
  site::MapOptions options;
  options.voxel_override_m = args.Number("--voxel", 0, 0.001, 10);
  options.memory_budget_bytes = memory_budget_bytes;
  options.refine_band_m = args.Number("--refine-band", -1, -1, 1000);
  options.threads = static_cast<unsigned>(args.Number("--threads", 0, 0, 64));
  options.progress = !args.Flag("--quiet");
  const std::size_t rss_before = PeakRssBytes();
  const site::SiteMap map = site::GenerateSiteMap(site, options);
  const std::size_t rss = PeakRssBytes();
  const auto& g = map.geometry;
  const std::size_t voxels = std::size_t{g.nx} * g.ny * g.nz;
  const unsigned threads = options.threads > 0 ? options.threads : std::thread::hardware_concurrency();

  const BenchMeasures measured{voxels, threads, rss, rss_before, load_seconds};
  if (args.Flag("--json")) {
    PrintBenchJson(args.ValueOr("--label", site.name), site, map, measured);
  } else {
    PrintBenchText(site, map, measured);
  }
  return 0;
}

}  // namespace tools::tables_cli
