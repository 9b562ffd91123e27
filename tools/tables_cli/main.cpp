// stickslip-tables: build, inspect and embed the table image (method §2:
// "all voxel values are precomputed"). See docs/table-tools.md.
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>

#include "tools/common/tool_error.hpp"
#include "tools/tables_cli/commands.hpp"

namespace {

constexpr const char* kUsage =
    "usage: stickslip-tables <command> [options]\n"
    "\n"
    "commands:\n"
    "  build       site + machine descriptions -> one table image\n"
    "  inspect     print an image's header and statistics, write slices of its map\n"
    "  embed       write an assembler (.S) or C++ (.cpp) file that puts an image in\n"
    "              the firmware's .table_image section\n"
    "  bench-site  generate a site's map and report time, EDT time and peak memory\n"
    "\n"
    "'stickslip-tables <command> --help' describes each command.\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string cmd = argv[1];
  try {
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (cmd == "build") return tools::tables_cli::RunBuild(argc, argv);
    if (cmd == "inspect") return tools::tables_cli::RunInspect(argc, argv);
    if (cmd == "embed") return tools::tables_cli::RunEmbed(argc, argv);
    if (cmd == "bench-site") return tools::tables_cli::RunBenchSite(argc, argv);
    std::fprintf(stderr, "stickslip-tables: unknown command \"%s\"\n\n%s", cmd.c_str(), kUsage);
    return 2;
  } catch (const tools::ToolError& e) {
    std::fprintf(stderr, "stickslip-tables %s: %s\n", cmd.c_str(), e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "stickslip-tables %s: out of memory (try a coarser grid.voxel or --memory-budget)\n",
                 cmd.c_str());
    return 1;
  } catch (const std::exception& e) {
    // Only a defect of the tool gets here: bad input is a ToolError (the
    // JSON reader and the file functions turn library errors into one).
    std::fprintf(stderr,
                 "stickslip-tables %s: stopped by an unexpected failure: %s (no output was written; this is a "
                 "defect of the tool: please report it with the input files)\n",
                 cmd.c_str(), e.what());
    return 1;
  }
}
