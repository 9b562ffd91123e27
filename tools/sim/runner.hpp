// Runs the firmware's own main loop (firmware::RunController) against the
// host HAL for one compiled scenario, and records the run.
#pragma once

#include <csignal>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hal/host/host_backend.hpp"
#include "tools/sim/run_trace.hpp"
#include "tools/sim/scenario.hpp"

namespace tools::sim {

struct RunInputs {
  std::vector<std::uint8_t> image;  // table image bytes
  CompiledScript script;
  std::string scenario_name;
  double period_s = 0.01;
  std::uint32_t expected_machine_id = 0;  // 0: the script's
  std::int32_t k_override_um = 0;
  bool collect_tlm = false;  // keep the "TLM <hex>" lines
  // Frames from this transport instead of the script's operator (a live
  // UDP link, a simulated station), until the script's cycles are spent or
  // *stop is set; real_time paces the cycles on the wall clock (a live run).
  hal::host::OperatorTransport* transport = nullptr;
  bool real_time = false;
  const volatile std::sig_atomic_t* stop = nullptr;
  // Each cycle's telemetry as it happens (a live run's stream to a station).
  std::function<void(const core::TelemetryRecord&)> on_telemetry;
};

struct RunResult {
  RunTrace trace;
  int controller_exit = 0;  // RunController's return value
  bool tables_valid = false;
  std::string tables_error;  // why the image was refused, if it was
  std::vector<std::string> tlm_lines;
};

RunResult RunSimulation(const RunInputs& inputs);

// One row per cycle, with units in the column names.
void WriteCycleCsv(const RunTrace& trace, const std::string& path);

}  // namespace tools::sim
