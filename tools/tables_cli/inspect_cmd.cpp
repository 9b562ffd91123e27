// stickslip-tables inspect: header, statistics and pictures of an image.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include <sys/resource.h>

#include "core/cycle/work_budget.hpp"
#include "core/tables/tables_view.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/cli_args.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/tables_cli/commands.hpp"
#include "tools/tables_cli/slices.hpp"

namespace tools::tables_cli {
namespace {

constexpr const char* kHelp =
    "usage: stickslip-tables inspect IMAGE [options]\n"
    "\n"
    "Validates the image with the core's parser (the check the firmware runs at\n"
    "boot), prints its header, map statistics (code histogram, min/max), links and\n"
    "spheres, and kinematics. Exits 1 if the image is refused.\n"
    "\n"
    "options:\n"
    "  --machine-id ID       also require this machine identity (hex 0x... or decimal)\n"
    "  --slices DIR          write slices of the distance map into DIR\n"
    "  --axis x|y|z          slice normal (default z)\n"
    "  --at F[,F...]         slice positions as fractions of the axis in [0, 1] (default 0.5)\n"
    "  --at-m M[,M...]       slice positions as world coordinates in metres (instead of --at)\n"
    "  --format pgm|svg|both picture format (default both)\n"
    "  --help                this text\n";

std::vector<double> NumberList(const std::string& text, const char* option) {
  std::vector<double> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v)) {
      throw ToolError("command line", option, "expected a comma-separated list of numbers, found \"" + text + "\"");
    }
    out.push_back(v);
  }
  if (out.empty()) throw ToolError("command line", option, "expected at least one number");
  return out;
}

std::uint32_t ParseId(const std::string& text) {
  try {
    std::size_t used = 0;
    const unsigned long long v = std::stoull(text, &used, 0);
    if (used == text.size() && v <= 0xFFFFFFFFull) return static_cast<std::uint32_t>(v);
  } catch (...) {
  }
  throw ToolError("command line", "--machine-id", "expected a 32-bit id (0x... or decimal), found \"" + text + "\"");
}

double Um(std::int32_t v) { return v * 1e-6; }

// The header: the image, its identities, the map's geometry, the measured
// accuracy figures.
void PrintHeader(const std::string& path, std::size_t file_bytes, const core::TablesView& view) {
  const core::TablesInfo& info = view.info;
  const core::VoxelGridGeometry& g = view.map.geometry();
  std::printf("image         %s: %u bytes (file %zu), format version %u, CRC-32 %s ok\n", path.c_str(),
              info.image_bytes, file_bytes, info.format_version, Hex32(info.crc32).c_str());
  std::printf("machine       \"%s\", id %s\n", info.machine_name, Hex32(info.machine_id).c_str());
  std::printf("site id       %s\n", Hex32(info.site_id).c_str());
  std::printf("map           %u x %u x %u = %zu voxels, rho %.4f m, delta %.4f m (saturates at %.3f m)\n", g.nx, g.ny,
              g.nz, view.map.voxel_count(), Um(g.voxel_um), Um(g.code_step_um), 255 * Um(g.code_step_um));
  std::printf("              origin (%.3f, %.3f, %.3f) m, far corner (%.3f, %.3f, %.3f) m\n", Um(g.origin_um.x),
              Um(g.origin_um.y), Um(g.origin_um.z), Um(g.origin_um.x) + g.nx * Um(g.voxel_um),
              Um(g.origin_um.y) + g.ny * Um(g.voxel_um), Um(g.origin_um.z) + g.nz * Um(g.voxel_um));
  std::printf("measured      map slack %.4f m, sphere beta %.4f m, suggested k %.3f m\n", Um(info.map_slack_um),
              Um(info.sphere_beta_um), Um(info.suggested_k_um));
}

// Code statistics: min, max, mean and a histogram in 32-code bands.
// Brick count and memory; bytes per voxel of the coarse map and of the map
// as seen at the fine resolution (every coarse voxel split into n^3).
void PrintBricks(const core::TablesView& view) {
  const core::VoxelMapView& map = view.map;
  const double coarse = static_cast<double>(map.voxel_count());
  const double brick_bytes = view.info.brick_bytes;
  if (!map.has_bricks()) {
    std::printf("bricks        none; map %.0f bytes, 1.000 bytes per voxel\n", coarse);
    return;
  }
  const core::BrickGrid& b = map.bricks();
  const double fine_voxels = coarse * b.subdivision * b.subdivision * b.subdivision;
  std::size_t voxels_with_brick = 0;  // voxels may share a brick, and superblocks a table
  for (std::uint32_t d = 0; d < b.directory_count; ++d) {
    if (b.directory[d] == core::kNoBrick) continue;
    const std::uint16_t* table = b.tables + std::size_t{b.directory[d]} * core::kBrickTableEntries;
    for (std::uint32_t e = 0; e < core::kBrickTableEntries; ++e) voxels_with_brick += table[e] != core::kNoBrick;
  }
  std::printf(
      "bricks        %u distinct bricks in %zu voxels, %u^3 fine voxels, rho_f %.4f m, delta_f %.4f m, band code <= "
      "%u (%.3f m), fine slack %.4f m\n",
      b.brick_count, voxels_with_brick, b.subdivision, Um(b.fine_voxel_um), Um(b.fine_code_step_um), b.band_max_code,
      b.band_max_code * Um(map.geometry().code_step_um), Um(view.info.fine_slack_um));
  constexpr std::uint32_t e = core::kBrickSuperblockEdge;
  std::printf(
      "              %u tables, %u directory entries over voxels [%u, %u) x [%u, %u) x [%u, %u); section %.0f bytes "
      "(%.1f%% of the map)\n",
      b.table_count, b.directory_count, e * b.box_first[0], e * (b.box_first[0] + b.box_count[0]), e * b.box_first[1],
      e * (b.box_first[1] + b.box_count[1]), e * b.box_first[2], e * (b.box_first[2] + b.box_count[2]), brick_bytes,
      100 * brick_bytes / (coarse + brick_bytes));
  std::printf("              bytes per voxel: %.3f coarse, %.5f effective at rho_f (%.1f%% of a uniform rho_f map)\n",
              (coarse + brick_bytes) / coarse, (coarse + brick_bytes) / fine_voxels,
              100 * (coarse + brick_bytes) / fine_voxels);
}

void PrintCodeStatistics(const core::TablesView& view) {
  const core::VoxelGridGeometry& g = view.map.geometry();
  std::size_t hist[256] = {};
  const std::uint8_t* codes = view.map.codes();
  const std::size_t n = view.map.voxel_count();
  for (std::size_t i = 0; i < n; ++i) ++hist[codes[i]];
  int lo = 0, hi = 255;
  while (lo < 255 && hist[lo] == 0) ++lo;
  while (hi > 0 && hist[hi] == 0) --hi;
  double mean = 0;
  for (int c = 0; c < 256; ++c) mean += static_cast<double>(c) * static_cast<double>(hist[c]);
  mean /= static_cast<double>(n);
  std::printf("codes         min %d, max %d, mean %.1f (distance %.3f m)\n", lo, hi, mean, mean * Um(g.code_step_um));
  std::printf("histogram     code range      distance (m)      voxels   share\n");
  auto row = [&](int a, int b) {
    std::size_t count = 0;
    for (int c = a; c <= b; ++c) count += hist[c];
    std::printf("              %3d..%-3d    %6.3f..%-6.3f %12zu  %5.1f%%\n", a, b, a * Um(g.code_step_um),
                (b + 1) * Um(g.code_step_um), count, 100.0 * static_cast<double>(count) / static_cast<double>(n));
  };
  row(0, 0);
  for (int a = 1; a < 255; a += 32) row(a, std::min(a + 31, 254));
  row(255, 255);
}

void PrintLinks(const core::TablesView& view) {
  const core::ManipulatorModel& model = view.model;
  std::printf("links         %u links, %u spheres\n", model.link_count, model.TotalSpheres());
  for (std::uint32_t l = 0; l < model.link_count; ++l) {
    const core::LinkModel& lm = model.links[l];
    std::int32_t rmin = 0, rmax = 0;
    for (std::uint32_t s = 0; s < lm.sphere_count; ++s) {
      const std::int32_t r = lm.spheres[s].radius_um;
      rmin = s == 0 ? r : std::min(rmin, r);
      rmax = s == 0 ? r : std::max(rmax, r);
    }
    std::printf("  %-16s %-8s %5u spheres, radius %.3f..%.3f m\n", view.link_names[l],
                lm.mode == core::LinkMode::kSlippery ? "slippery" : "sticky", lm.sphere_count, Um(rmin), Um(rmax));
  }
  // The cycle's budget must admit the model's largest single step: a model
  // whose step passes the default raises the budget, and with it the
  // cycle's worst case (docs/cycle-budget.md, "The work budget").
  const std::uint32_t step = core::MinCycleWorkBudget(model);
  std::printf("work budget   largest step %u units; the default budget %u units%s\n", step,
              core::kDefaultCycleWorkBudget,
              step > core::kDefaultCycleWorkBudget
                  ? " is raised to it, and the cycle's worst case grows with it (docs/cycle-budget.md)"
                  : " admits it");
}

// The buried utilities, sticky for every link: one line per capsule.
void PrintUtilities(const core::TablesView& view) {
  const std::uint32_t n = view.info.utility_count;
  if (n == 0) {
    std::printf("utilities     none\n");
    return;
  }
  std::printf("utilities     %u pipe segment(s), sticky for every link, not in the map\n", n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const core::CapsuleUm c = core::UtilityCapsuleAt(view, i);
    std::printf("  %2u  (%.3f, %.3f, %.3f) to (%.3f, %.3f, %.3f) m, radius %.3f m\n", i, Um(c.a_um.x), Um(c.a_um.y),
                Um(c.a_um.z), Um(c.b_um.x), Um(c.b_um.y), Um(c.b_um.z), Um(c.radius_um));
  }
}

void PrintKinematics(const core::TablesView& view) {
  if (view.has_kinematics) {
    const core::ExcavatorParams& k = view.kinematics;
    const double turn_deg = 360.0 / 4294967296.0;
    std::printf("kinematics    base (%.3f, %.3f, %.3f) m, heading %.2f deg\n", Um(k.base_position_um.x),
                Um(k.base_position_um.y), Um(k.base_position_um.z), k.base_heading.raw * turn_deg);
    std::printf(
        "              swing height %.3f m, boom foot (%.3f, %.3f) m, boom %.3f m, stick %.3f m, bucket %.3f m\n",
        Um(k.swing_height_um), Um(k.boom_foot_x_um), Um(k.boom_foot_z_um), Um(k.boom_length_um), Um(k.stick_length_um),
        Um(k.bucket_length_um));
    static const char* kJoints[4] = {"swing", "boom", "stick", "bucket"};
    for (int j = 0; j < 4; ++j) {
      std::printf("              %-6s [%8.2f, %8.2f] deg, max rate %.2f deg/s\n", kJoints[j],
                  k.joint_min[j].raw * turn_deg, k.joint_max[j].raw * turn_deg,
                  k.joint_rate_max_per_s[j].raw * turn_deg);
    }
  } else {
    std::printf("kinematics    none\n");
  }
}

// The slice indices along axis a: --at-m world coordinates, else --at
// fractions of the axis.
std::vector<std::size_t> SliceIndices(const CliArgs& args, const core::VoxelGridGeometry& g, int a) {
  const std::size_t dims[3] = {g.nx, g.ny, g.nz};
  const double origin[3] = {Um(g.origin_um.x), Um(g.origin_um.y), Um(g.origin_um.z)};
  std::vector<std::size_t> indices;
  if (args.Has("--at-m")) {
    for (double m : NumberList(args.Value("--at-m"), "--at-m")) {
      const double idx = std::floor((m - origin[a]) / Um(g.voxel_um));
      if (idx < 0 || idx >= static_cast<double>(dims[a])) {
        throw ToolError("command line", "--at-m", "coordinate " + std::to_string(m) + " m lies outside the map");
      }
      indices.push_back(static_cast<std::size_t>(idx));
    }
  } else {
    for (double f : NumberList(args.ValueOr("--at", "0.5"), "--at")) {
      if (f < 0 || f > 1) throw ToolError("command line", "--at", "fractions must lie in [0, 1]");
      indices.push_back(static_cast<std::size_t>(std::lround(f * static_cast<double>(dims[a] - 1))));
    }
  }
  return indices;
}

// --slices DIR: pictures of the map across axis ("x", "y" or "z"), in format
// ("pgm", "svg" or "both").
void WriteSlices(const CliArgs& args, const core::TablesView& view, const std::string& axis,
                 const std::string& format) {
  const core::VoxelGridGeometry& g = view.map.geometry();
  const std::string dir = args.Value("--slices");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw ToolError(dir, "", "cannot create the slice directory: " + ec.message());
  const int a = axis == "x" ? 0 : (axis == "y" ? 1 : 2);
  const std::vector<std::size_t> indices = SliceIndices(args, g, a);
  for (std::size_t idx : indices) {
    const Slice s = ExtractSlice(view.map, a, idx);
    const std::string stem = (std::filesystem::path(dir) / SliceStem(a, idx)).string();
    if (format != "svg") {
      WriteFileAtomically(stem + ".pgm", SliceToPgm(s));
      std::printf("slice         %s.pgm\n", stem.c_str());
    }
    if (format != "pgm") {
      WriteFileAtomically(stem + ".svg", SliceToSvg(s));
      std::printf("slice         %s.svg\n", stem.c_str());
    }
  }
}

}  // namespace

std::string Hex32(std::uint32_t v) {
  char s[16];
  std::snprintf(s, sizeof s, "0x%08x", v);
  return s;
}

std::size_t PeakRssBytes() {
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) != 0) return 0;
  return static_cast<std::size_t>(u.ru_maxrss) * 1024;  // Linux reports KiB
}

int RunInspect(int argc, char** argv) {
  const CliArgs args(argc, argv, 2, {"--machine-id", "--slices", "--axis", "--at", "--at-m", "--format"},
                     {"--help", "-h"});
  if (args.Flag("--help") || args.Flag("-h")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (args.positional().size() != 1) throw ToolError("command line", "IMAGE", "expected exactly one image file");
  const std::string path = args.positional()[0];
  const std::uint32_t expected = args.Has("--machine-id") ? ParseId(args.Value("--machine-id")) : core::kAnyMachine;
  const std::string axis = args.ValueOr("--axis", "z");
  if (axis != "x" && axis != "y" && axis != "z") {
    throw ToolError("command line", "--axis", "expected x, y or z, found \"" + axis + "\"");
  }
  const std::string format = args.ValueOr("--format", "both");
  if (format != "pgm" && format != "svg" && format != "both") {
    throw ToolError("command line", "--format", "expected pgm, svg or both, found \"" + format + "\"");
  }
  if (args.Has("--at") && args.Has("--at-m"))
    throw ToolError("command line", "--at-m", "give --at or --at-m, not both");

  const std::vector<std::uint8_t> bytes = ReadBinaryFile(path);
  // The parser wants 4-byte alignment, as the firmware's flash section has.
  std::vector<std::uint32_t> aligned((bytes.size() + 3) / 4);
  if (!bytes.empty()) std::memcpy(aligned.data(), bytes.data(), bytes.size());
  const auto* img = reinterpret_cast<const std::uint8_t*>(aligned.data());
  core::TablesView view{};
  core::ImageFault fault = core::ImageFault::kNone;
  std::uint32_t fault_at = 0;
  const core::Status st = core::ParseTablesImage(img, bytes.size(), expected, view, fault, fault_at);
  if (st != core::Status::kOk) {
    // The firmware's verdict, word for word, and where the refused field lies.
    const std::string where = fault_at != 0 ? " (the field at byte " + std::to_string(fault_at) + ")" : "";
    throw ToolError(
        path, "", std::string("image refused (") + core::StatusName(st) + "): " + core::ImageFaultName(fault) + where);
  }
  PrintHeader(path, bytes.size(), view);
  PrintCodeStatistics(view);
  PrintBricks(view);
  PrintLinks(view);
  PrintUtilities(view);
  PrintKinematics(view);
  if (args.Has("--slices")) WriteSlices(args, view, axis, format);
  return 0;
}

}  // namespace tools::tables_cli
