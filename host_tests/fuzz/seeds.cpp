// Writes the seed corpora that are binary and generated from committed
// sources (the text formats' seeds are the reference files themselves):
//
//   stickslip-fuzz-seeds OUTDIR SOURCE_DIR
//
//   OUTDIR/image/       small table images: valid, with two fine bricks,
//                       with two buried pipes, without kinematics, all links sticky, and one with
//                       a broken CRC
//   OUTDIR/run_script/  the reference and test scenarios compiled, cut to
//                       their first 40 cycles
#include <algorithm>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "core/map/brick_grid.hpp"
#include "core/tables/image_format.hpp"
#include "core/tables/tables_view.hpp"
#include "fuzz_tables.hpp"
#include "hal/common/run_script.hpp"
#include "tools/sim/scenario.hpp"
#include "tools/tables/image_writer.hpp"

namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kSeedCycles = 40;

void Write(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void WriteImages(const fs::path& dir) {
  fs::create_directories(dir);
  const test_support::MapSpec spec = fuzz::SmallMapSpec();
  const tools::ImageContents valid = test_support::TestContents(spec, test_support::CornerStencil(8.0, -1.8, 4.0));
  Write(dir / "small.img", tools::BuildTablesImage(valid));

  tools::ImageContents no_kinematics = valid;
  no_kinematics.kinematics.reset();
  Write(dir / "no-kinematics.img", tools::BuildTablesImage(no_kinematics));

  tools::ImageContents sticky = valid;
  for (tools::ImageLink& l : sticky.links) l.mode = core::LinkMode::kSticky;
  Write(dir / "all-sticky.img", tools::BuildTablesImage(sticky));

  // Two fine bricks (2^3 fine voxels each) in the first superblock, so the
  // fuzzer starts from a valid brick section (core/tables/brick_section).
  tools::ImageContents bricks = valid;
  tools::BrickData& b = bricks.bricks;
  b.subdivision = 2;
  b.fine_code_step_um = valid.geometry.code_step_um / 2;
  b.fine_slack_um = b.fine_code_step_um;
  const std::uint32_t e = core::kBrickSuperblockEdge;
  const std::uint32_t sx = (valid.geometry.nx + e - 1) / e, sy = (valid.geometry.ny + e - 1) / e,
                      sz = (valid.geometry.nz + e - 1) / e;
  b.directory.assign(std::size_t{sx} * sy * sz, core::kNoBrick);
  b.directory[0] = 0;
  b.tables.assign(core::kBrickTableEntries, core::kNoBrick);
  for (std::uint16_t v = 0; v < 2; ++v) {
    b.tables[v] = v;  // voxels (0, 0, 0) and (1, 0, 0)
    const std::uint8_t coarse = valid.codes[v];
    b.band_max_code = std::max(b.band_max_code, coarse);
    for (int f = 0; f < 8; ++f) b.codes.push_back(static_cast<std::uint8_t>(std::min(255, 2 * coarse)));
  }
  const std::vector<std::uint8_t> with_bricks = tools::BuildTablesImage(bricks);
  core::TablesView view;
  core::ImageFault fault = core::ImageFault::kNone;
  if (core::ParseTablesImage(with_bricks.data(), with_bricks.size(), bricks.machine_id, view, fault) !=
      core::Status::kOk) {
    throw std::runtime_error("the bricks seed image is refused: " + std::string(core::ImageFaultName(fault)));
  }
  Write(dir / "bricks.img", with_bricks);

  // Two buried utilities near the map, so that mutations reach the utility
  // records and the controller's utility pass.
  tools::ImageContents pipes = valid;
  pipes.utilities = {{{100000, -200000, 50000}, {900000, 300000, 50000}, 80000}, {{0, 0, 0}, {0, 0, 0}, 1}};
  const std::vector<std::uint8_t> with_pipes = tools::BuildTablesImage(pipes);
  if (core::ParseTablesImage(with_pipes.data(), with_pipes.size(), pipes.machine_id, view, fault) !=
      core::Status::kOk) {
    throw std::runtime_error("the pipes seed image is refused: " + std::string(core::ImageFaultName(fault)));
  }
  Write(dir / "pipes.img", with_pipes);

  std::vector<std::uint8_t> bad_crc = tools::BuildTablesImage(valid);
  bad_crc[core::image::offset::kCrc] ^= 0x01;
  Write(dir / "bad-crc.img", bad_crc);
}

void WriteRunScripts(const fs::path& dir, const fs::path& source) {
  fs::create_directories(dir);
  std::vector<fs::path> scenarios = {source / "host_tests/firmware/data/fw_demo_scenario.json",
                                     source / "host_tests/tools/sim/data/corner_test.json"};
  for (const auto& e : fs::directory_iterator(source / "tools/reference/scenarios")) scenarios.push_back(e.path());
  for (const fs::path& p : scenarios) {
    std::vector<std::uint8_t> bytes = tools::sim::CompileRunScript(tools::sim::LoadScenario(p.string()), 0, 0).bytes;
    const std::uint32_t cycles = core::image::ReadU32(bytes.data() + 8);
    if (cycles > kSeedCycles) {
      core::image::WriteU32(bytes.data() + 8, kSeedCycles);
      bytes.resize(hal::kRunScriptHeaderBytes + kSeedCycles * hal::kRunScriptCommandBytes);
    }
    Write(dir / (p.stem().string() + ".run"), bytes);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: stickslip-fuzz-seeds OUTDIR SOURCE_DIR\n";
    return 2;
  }
  try {
    WriteImages(fs::path(argv[1]) / "image");
    WriteRunScripts(fs::path(argv[1]) / "run_script", argv[2]);
  } catch (const std::exception& e) {
    std::cerr << "stickslip-fuzz-seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
