// Writes the seed corpora that are binary and generated from committed
// sources (the text formats' seeds are the reference files themselves):
//
//   stickslip-fuzz-seeds OUTDIR SOURCE_DIR
//
//   OUTDIR/image/       small table images: valid, without kinematics, all
//                       links sticky, and one with a broken CRC
//   OUTDIR/run_script/  the reference and test scenarios compiled, cut to
//                       their first 40 cycles
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "core/tables/image_format.hpp"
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
