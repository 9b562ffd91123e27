// The machine description (tools::machine::ParseMachineDescription), as if
// it were tools/reference/machines/excavator-20t.json, so the reference STL
// resolves. Sphere generation is not run: it takes seconds per machine.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "tools/machine/machine_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::Text(data, size);
  fuzz::AcceptsOrRefuses([&] {
    const tools::machine::MachineDescription d =
        tools::machine::ParseMachineDescription(text, STICKSLIP_FUZZ_REFERENCE_DIR "/machines/fuzz-machine.json");
    fuzz::Require(d.links.size() == core::kExcavatorLinkCount, "an accepted machine has every link");
  });
  return 0;
}
