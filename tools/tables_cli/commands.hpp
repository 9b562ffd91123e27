// Subcommands of stickslip-tables (docs/table-tools.md). Each returns the
// process exit code and throws tools::ToolError for bad input.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tools::tables_cli {

int RunBuild(int argc, char** argv);
int RunInspect(int argc, char** argv);
int RunEmbed(int argc, char** argv);
int RunBenchSite(int argc, char** argv);

// Peak resident set size of this process, in bytes (getrusage).
std::size_t PeakRssBytes();

// "0x1234abcd".
std::string Hex32(std::uint32_t v);

}  // namespace tools::tables_cli
