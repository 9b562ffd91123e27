// ESRI ASCII grids (tools::site::ParseAscGrid): terrain and heightfields.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "tools/site/grid_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::Text(data, size);
  fuzz::AcceptsOrRefuses([&] { tools::site::ParseAscGrid(text, "fuzz.asc"); });
  return 0;
}
