#include "tools/link_campaign/station_run.hpp"

#include <cmath>
#include <cstring>

#include "core/tables/tables_view.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"

namespace tools::link_campaign {

LinkSetup LoadSetup(const std::string& tables_path) {
  LinkSetup setup;
  setup.image = ReadBinaryFile(tables_path);
  // Parsed from an aligned copy, as the HAL does.
  std::vector<std::uint32_t> aligned((setup.image.size() + 3) / 4 + 1, 0);
  if (!setup.image.empty()) std::memcpy(aligned.data(), setup.image.data(), setup.image.size());
  core::TablesView view{};
  core::ImageFault fault{};
  if (core::ParseTablesImage(reinterpret_cast<const std::uint8_t*>(aligned.data()), setup.image.size(),
                             core::kAnyMachine, view, fault) != core::Status::kOk) {
    throw ToolError(tables_path, "",
                    std::string("not a valid table image: ") + core::ImageFaultName(fault) +
                        " (build it with stickslip-tables build)");
  }
  setup.machine_id = view.info.machine_id;
  return setup;
}

sim::Scenario Truncated(const sim::Scenario& scenario, double seconds) {
  sim::Scenario s = scenario;
  s.phases.clear();
  double left = seconds;
  for (const sim::Phase& p : scenario.phases) {
    if (left <= 0) break;
    s.phases.push_back(p);
    if (p.duration_s > left) s.phases.back().duration_s = left;
    left -= p.duration_s;
  }
  if (left > 0 && !s.phases.empty()) s.phases.back().duration_s += left;  // hold the last phase's command
  return s;
}

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * u;
}

StationRun RunWithStation(const LinkSetup& setup, const sim::Scenario& scenario, const sim::StationLinkModel& link,
                          const sim::StationOperator& op, double tail_s, bool stop_when_done, double linger_s) {
  const sim::CompiledScript played = sim::CompileRunScript(scenario, setup.machine_id, 0);
  sim::Scenario with_tail = scenario;
  if (tail_s > 0) with_tail.phases.push_back({"tail: neutral", tail_s});
  sim::RunInputs run;
  run.image = setup.image;
  run.expected_machine_id = setup.machine_id;
  run.script = tail_s > 0 ? sim::CompileRunScript(with_tail, setup.machine_id, 0) : played;
  run.scenario_name = scenario.name;
  run.period_s = scenario.period_s;
  sim::SimulatedStation station(played.bytes, setup.machine_id, link, op, played.cycle_count);
  station.set_linger_us(static_cast<std::uint64_t>(std::llround(linger_s * 1e6)));
  run.transport = &station;
  run.real_time = false;
  if (stop_when_done) run.stop = station.finished();
  StationRun out;
  out.result = sim::RunSimulation(run);
  out.deliveries = station.deliveries();
  out.station = station.stats();
  out.script_cycles = played.cycle_count;
  return out;
}

}  // namespace tools::link_campaign
