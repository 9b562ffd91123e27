// stickslip-tables build: site + machine -> one verified table image.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/tables/tables_view.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/cli_args.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/machine/machine_model.hpp"
#include "tools/site/site.hpp"
#include "tools/tables/compose_image.hpp"
#include "tools/tables/image_writer.hpp"
#include "tools/tables_cli/commands.hpp"

namespace tools::tables_cli {
namespace {

constexpr const char* kHelp =
    "usage: stickslip-tables build --site SITE.json --machine MACHINE.json -o OUT.img [options]\n"
    "\n"
    "Generates the site's voxel distance map and the machine's sphere model, places\n"
    "the machine at the site's machine position and heading, and writes one table\n"
    "image (verified by the core's own parser before it is written; written to a\n"
    "temporary file and renamed, so a failed run leaves no output).\n"
    "\n"
    "options:\n"
    "  --site FILE            site description (docs/site-format.md)\n"
    "  --machine FILE         machine description (docs/machine-format.md)\n"
    "  -o, --output FILE      the image to write\n"
    "  --accuracy M           sphere-model target accuracy in metres (default: the file's)\n"
    "  --memory-budget GB     refuse maps needing more working memory (default 2)\n"
    "  --refine-band M        exact refinement only below this EDT bound (default: all\n"
    "                         unsaturated voxels)\n"
    "  --threads N            worker threads (default: all cores)\n"
    "  --quiet                no progress lines on stderr\n"
    "  --help                 this text\n";

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Refuse to write what the controller would refuse to load: the image must
// pass the core's own parser. Returns the CRC-32 that parser read.
std::uint32_t CheckBootable(const std::vector<std::uint8_t>& image, std::uint32_t machine_id,
                            const std::string& out_path) {
  core::TablesView view{};
  core::ImageFault fault = core::ImageFault::kNone;
  std::vector<std::uint32_t> aligned((image.size() + 3) / 4);
  std::memcpy(aligned.data(), image.data(), image.size());
  if (core::ParseTablesImage(reinterpret_cast<const std::uint8_t*>(aligned.data()), image.size(), machine_id, view,
                             fault) != core::Status::kOk) {
    // The inputs passed the tools' checks, but the controller's boot check
    // has the last word: name its reason rather than write a dead image.
    throw ToolError(out_path, "",
                    std::string("the controller's boot check refuses the built image: ") + core::ImageFaultName(fault) +
                        "; nothing written (check the value it names against "
                        "docs/machine-format.md and docs/site-format.md)");
  }
  return view.info.crc32;
}

// What was built and written, and how long it took.
struct BuildSummary {
  const std::string& machine_path;
  const std::string& out_path;
  const ImageContents& contents;
  std::size_t image_bytes;
  std::uint32_t image_crc32;
  double machine_seconds;
  double total_seconds;
};

void PrintBuildSummary(const site::Site& site, const site::SiteMap& map, const machine::GeneratedMachine& m,
                       const BuildSummary& b) {
  const auto& g = map.geometry;
  const std::size_t voxels = std::size_t{g.nx} * g.ny * g.nz;
  std::size_t spheres = 0;
  for (const auto& l : m.links) spheres += l.spheres.size();
  std::printf("site      %s (%s), id %s\n", site.name.c_str(), site.path.c_str(), Hex32(site.site_id).c_str());
  for (const auto& note : site.data_notes) std::printf("data      %s\n", note.c_str());
  std::printf("map       %u x %u x %u = %zu voxels, rho %.3f m, delta %.4f m (saturates at %.2f m)\n", g.nx, g.ny, g.nz,
              voxels, g.voxel_um * 1e-6, g.code_step_um * 1e-6, 255 * g.code_step_um * 1e-6);
  std::printf("          %zu occupied, %zu refined exactly, %zu in the padded EDT grid\n", map.occupied_voxels,
              map.refined_voxels, map.padded_voxels);
  std::printf("slack     worst %.4f m over %zu voxels checked (code * delta <= exact distance)\n", map.worst_slack_m,
              map.slack_checked);
  if (map.bricks.BrickCount() != 0) {
    const std::uint32_t n = map.bricks.subdivision;
    std::printf(
        "bricks    %zu of %zu candidate voxels (%u distinct bricks), %u^3 at rho_f %.4f m, delta_f %.4f m, %llu "
        "bytes, fine slack worst %.4f m, %.3f s\n",
        map.brick_voxels, map.fine_candidates, map.bricks.BrickCount(), n, g.voxel_um * 1e-6 / n,
        map.bricks.fine_code_step_um * 1e-6,
        static_cast<unsigned long long>(map.bricks.SectionBytes(map.bricks.Box(g.nx, g.ny, g.nz))),
        map.fine_worst_slack_m, map.bricks_seconds);
  }
  // What the mesh import repaired, so the user sees what the map is made of.
  for (const auto& o : site.obstacles) {
    if (o->Kind() == site::ObstacleKind::kMesh) std::printf("obstacle  %s\n", o->Describe().c_str());
  }
  std::printf("machine   %s (%s), id %s, %zu links, %zu spheres, beta %.4f m (target %.3f m)\n", m.name.c_str(),
              b.machine_path.c_str(), Hex32(m.machine_id).c_str(), m.links.size(), spheres, m.beta_max_m,
              m.target_accuracy_m);
  for (std::size_t i = 0; i < m.links.size(); ++i) {
    const auto& l = m.links[i];
    const double beta = i < m.reports.size() ? m.reports[i].beta_m : 0;
    const double gap = i < m.reports.size() ? m.reports[i].coverage_gap_m : 0;
    std::printf("  link %-16s %-8s %5zu spheres  beta %.4f m  coverage gap %.4f m\n", l.name.c_str(),
                l.mode == core::LinkMode::kSlippery ? "slippery" : "sticky", l.spheres.size(), beta, gap);
    if (i >= m.reports.size()) continue;
    for (const auto& r : m.reports[i].regions) {
      std::printf("    region %-14s %5zu spheres meet it  beta %.4f m (target %.3f m)\n", r.name.c_str(),
                  r.spheres_meeting, r.beta_bound_m, r.target_m);
    }
  }
  std::printf("placement base (%.3f, %.3f, %.3f) m, heading %.2f deg\n", site.machine_position_m.x,
              site.machine_position_m.y, site.machine_position_m.z,
              site.machine_heading_rad * 180 / 3.14159265358979323846);
  std::printf("k         %.3f m (%s)\n", b.contents.suggested_k_um * 1e-6, site.has_suggested_k ? "site" : "machine");
  std::printf("timings   map %.3f s (rasterise %.3f, EDT %.3f, refine %.3f), machine %.3f s, total %.3f s\n",
              map.total_seconds, map.raster_seconds, map.edt_seconds, map.refine_seconds, b.machine_seconds,
              b.total_seconds);
  std::printf("wrote     %s: %zu bytes, CRC-32 %s, peak RSS %.0f MB\n", b.out_path.c_str(), b.image_bytes,
              Hex32(b.image_crc32).c_str(), static_cast<double>(PeakRssBytes()) / 1e6);
}

}  // namespace

int RunBuild(int argc, char** argv) {
  const CliArgs args(
      argc, argv, 2,
      {"--site", "--machine", "-o", "--output", "--accuracy", "--memory-budget", "--refine-band", "--threads"},
      {"--quiet", "--help", "-h"});
  if (args.Flag("--help") || args.Flag("-h")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (!args.positional().empty()) {
    throw ToolError("command line", args.positional()[0], "unexpected argument (see --help)");
  }
  const std::string site_path = args.Value("--site");
  const std::string machine_path = args.Value("--machine");
  if (args.Has("-o") && args.Has("--output")) throw ToolError("command line", "-o", "give -o or --output, not both");
  const std::string out_path = args.Has("-o") ? args.Value("-o") : args.Value("--output");
  const bool progress = !args.Flag("--quiet");

  const auto t0 = Clock::now();
  const double memory_budget_bytes = args.Number("--memory-budget", 2.0, 1e-6, 1024) * 1e9;
  const site::Site site = site::LoadSite(site_path, memory_budget_bytes);  // data files count too
  site::MapOptions options;
  options.memory_budget_bytes = memory_budget_bytes;
  options.refine_band_m = args.Number("--refine-band", -1, -1, 1000);
  options.threads = static_cast<unsigned>(args.Number("--threads", 0, 0, 64));
  options.progress = progress;
  const site::SiteMap map = site::GenerateSiteMap(site, options);

  const auto t_machine = Clock::now();
  const machine::GeneratedMachine m =
      machine::GenerateMachine(machine_path, args.Number("--accuracy", 0, 0, 10), progress);
  const double machine_seconds = Since(t_machine);

  const ImageContents c = ComposeImage(site, map, m);
  const std::vector<std::uint8_t> image = BuildTablesImage(c);

  const std::uint32_t crc32 = CheckBootable(image, m.machine_id, out_path);
  WriteFileAtomically(out_path, image.data(), image.size());
  const double total = Since(t0);

  PrintBuildSummary(site, map, m, {machine_path, out_path, c, image.size(), crc32, machine_seconds, total});
  return 0;
}

}  // namespace tools::tables_cli
