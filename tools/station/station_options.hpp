// stickslip-station's command line. Every bad value is a ToolError naming
// the option and saying what was expected.
#pragma once

#include <cstdint>
#include <string>

#include "tools/link/endpoint.hpp"

namespace tools::station {

extern const char* const kStationUsage;

struct StationOptions {
  std::string tables_path;
  bool has_peer = false;  // false: replay only, no commands are sent
  bool tcp = false;
  link::LinkAddress peer;
  std::uint32_t machine_id = 0;  // 0: the table image's
  std::uint32_t station_id = 0x53544E31u;
  std::uint16_t telemetry_port = 47001;  // 0: a free one, printed
  std::uint16_t http_port = 47080;       // 0: a free one, printed
  std::string web_root;
  std::string site_path;
  std::string replay_path;
  std::string board_tlm_path;  // a board's console file (QEMU -serial file:), its TLM lines as telemetry
  double k_m = 0;              // 0: the image's suggested k
};

StationOptions ParseStationOptions(int argc, char** argv);

}  // namespace tools::station
