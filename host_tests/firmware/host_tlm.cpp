// The host side of the bit-identity test: runs the firmware's own loop
// (firmware::RunController) against the host HAL (hal/host, the same
// hal::SimulatedMachine the boards use) for a table image and a run script,
// and prints the same "TLM <hex>" lines the boards print on their UART.
//
//   stickslip-fw-host-tlm TABLES.img RUN.bin
//
// Exit code: RunController's (0 ran clean, 1 ended with a latched fault),
// 2 on bad input.
#include <cstdint>
#include <iostream>
#include <string>

#include "core/cycle/telemetry_codec.hpp"
#include "firmware/controller_loop.hpp"
#include "hal/host/host_backend.hpp"
#include "tools/common/atomic_file.hpp"

int main(int argc, char** argv) {
  try {
    if (argc != 3) {
      std::cerr << "usage: stickslip-fw-host-tlm TABLES.img RUN.bin\n";
      return 2;
    }
    hal::host::HostRun run;
    run.table_image = tools::ReadBinaryFile(argv[1]);
    run.run_script = tools::ReadBinaryFile(argv[2]);
    run.on_cycle = [](const core::TelemetryRecord& record, const core::JointAngles&) {
      std::uint8_t bytes[core::kTelemetryBytes];
      char hex[2 * core::kTelemetryBytes + 1];
      core::EncodeTelemetry(record, bytes);
      core::TelemetryToHex(bytes, hex);
      std::cout << "TLM " << hex << "\n";
    };
    run.on_log = [](const std::string& line) { std::cout << line << "\n"; };
    run.on_zone_line = [](const std::string& line) { std::cout << line << "\n"; };
    if (hal::host::Configure(run) != core::Status::kOk) {
      std::cerr << argv[2] << ": " << hal::host::ConfigureError() << "\n";
      return 2;
    }
    return firmware::RunController();
  } catch (const std::exception& e) {
    std::cerr << "stickslip-fw-host-tlm: " << e.what() << "\n";
    return 2;
  }
}
