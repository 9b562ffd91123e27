// stickslip-sim: runs the controller's firmware loop against the simulated
// excavator for a scenario, and reports what it dug.
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "hal/host/udp_link.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/cli_args.hpp"
#include "tools/common/json_reader.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/common/tool_main.hpp"
#include "tools/sim/run_report.hpp"
#include "tools/sim/runner.hpp"
#include "tools/sim/scenario.hpp"
#include "tools/sim/telemetry_sender.hpp"
#include "tools/tables/image_writer.hpp"

namespace {

constexpr const char* kUsage = R"(stickslip-sim: run the Stickslip controller against a simulated excavator

usage:
  stickslip-sim run --tables T.img --scenario S.json (--machine M.json | --machine-id HEX)
                    [--site SITE.json] [--out DIR] [--seed N] [--k METRES] [--tlm FILE] [--quiet]
                    [--slide paper|tangent] [--check | --check-safety]
                    [--live [--port P] [--reply-port Q] [--duration-s D] [--telemetry-port T]]
      Runs the firmware's main loop for the scenario. Writes DIR/log.csv (one row per cycle),
      DIR/summary.json and, with --site, the soil model, metrics and SVG pictures.
      --tlm writes the per-cycle telemetry as "TLM <hex>" lines, as the firmware prints them.
      --check exits 1 unless nothing was dug beyond the stencil, the sticky links stayed clear of k, the
      teeth never entered the stencil and the shape is within tolerance; --check-safety drops the shape.
      --slide overrides the scenario's slide rule: "paper" is method §3.2's Λ alone, "tangent" (the
      controller's default) adds the tangent slide for sloped stencils (docs/slides.md).
      --approach-band METRES overrides the scenario's approach_band_m: fractional λ, the band above k
      in which the bucket slows towards an obstacle (0: off; docs/slides.md). compile and sweep take it too.
      --warning-band METRES overrides the scenario's warning_band_m: the warning zone above k, reported
      per link in telemetry, on the warning output and in the incursion log (docs/simulation.md).
      --live [--port P] [--reply-port Q] [--duration-s D]: a live run in real time. The operator's
      command frames (docs/link-format.md) come as UDP datagrams to 127.0.0.1:P (default 47000), and
      each cycle's return frame goes back to the last sender (or to 127.0.0.1:Q). The scenario sets the
      run (period, start, plant, k, the link's station ID and timeout) and its phases only the duration,
      unless --duration-s D is given; Ctrl-C ends the run early, and the outputs are written as usual.
      --telemetry-port T also sends each cycle's telemetry record (the bytes of a "TLM" line) as one
      UDP datagram to 127.0.0.1:T, for the operator station's view (stickslip-station).
  stickslip-sim compile --scenario S.json (--machine M.json | --machine-id HEX) -o RUN.bin [--seed N] [--k METRES]
                       [--slide paper|tangent] [--live [--duration-s D]]
      Compiles the scenario (phases and seeded operator error) into the binary run script that the
      boards embed. --live (or the scenario's "link": {"source": "live"}) makes it a live script: a
      board then takes the operator's frames on its link UART (docs/firmware.md), and the phases only
      set the duration, unless --duration-s D is given.
  stickslip-sim sweep --tables T.img --scenario S.json --machine M.json --site SITE.json --seeds N
                      [--first-seed S] [--direction-deg D] [--magnitude M] [--out DIR]
                      [--slide paper|tangent] [--check | --check-safety]
      Runs the scenario N times with random operator error (default ±30° direction, ±50% magnitude)
      and reports the spread. --check exits 1 if any run dug beyond the stencil or a sticky link
      came closer than k.

exit codes: 0 success; 1 a --check failed; 2 bad input; 3 the tables were refused (the machine stayed
in the safe state).
)";

std::uint32_t MachineId(const tools::CliArgs& args) {
  if (args.Has("--machine-id")) {
    const std::string v = args.Value("--machine-id");
    std::size_t used = 0;
    unsigned long id = 0;
    try {
      id = std::stoul(v, &used, 16);
    } catch (...) {
      used = 0;
    }
    if (used != v.size() || id == 0 || id > 0xFFFFFFFFul) {
      throw tools::ToolError("command line", "--machine-id", "expected a non-zero 32-bit hex id, found \"" + v + "\"");
    }
    return static_cast<std::uint32_t>(id);
  }
  if (!args.Has("--machine")) {
    throw tools::ToolError("command line", "--machine",
                           "give the machine description (--machine M.json) or --machine-id");
  }
  // The identity the table tools stamp into images: FNV-1a of the canonical JSON.
  return tools::Fnv1a32(tools::JsonReader::ParseFile(args.Value("--machine")).dump());
}

std::int32_t KUm(const tools::CliArgs& args) {
  return static_cast<std::int32_t>(std::llround(args.Number("--k", 0, 0, 2) * 1e6));
}

// --slide overrides the scenario's "slide".
tools::sim::Scenario LoadScenarioWithOptions(const tools::CliArgs& args) {
  tools::sim::Scenario scenario = tools::sim::LoadScenario(args.Value("--scenario"));
  if (args.Has("--slide"))
    scenario.slide = tools::sim::ParseSlideRule(args.Value("--slide"), "command line", "--slide");
  if (args.Has("--approach-band")) scenario.approach_band_m = args.Number("--approach-band", 0, 0, 2);
  if (args.Has("--warning-band")) scenario.warning_band_m = args.Number("--warning-band", 0, 0, 2);
  return scenario;
}

std::uint64_t Seed(const tools::CliArgs& args) {
  return static_cast<std::uint64_t>(args.Number("--seed", 0, 0, 9.0e15));
}

// --live: the frames bring the commands, and the scenario's phases make way
// for one at neutral of the asked duration.
void MakeLive(const tools::CliArgs& args, tools::sim::Scenario& scenario) {
  scenario.link.source = hal::RunOperatorSource::kLive;
  if (!args.Has("--duration-s")) return;
  tools::sim::Phase live;
  live.name = "live";
  live.duration_s = args.Number("--duration-s", 0, 0.05, 86400);
  scenario.phases = {live};
}

int Compile(const tools::CliArgs& args) {
  tools::sim::Scenario scenario = LoadScenarioWithOptions(args);
  if (args.Has("--duration-s") && !args.Flag("--live"))
    throw tools::ToolError("command line", "--duration-s", "only with --live");
  if (args.Flag("--live")) MakeLive(args, scenario);
  const auto script = tools::sim::CompileRunScript(scenario, MachineId(args), KUm(args), Seed(args));
  tools::WriteFileAtomically(args.Value("-o"), script.bytes.data(), script.bytes.size());
  std::cout << "run script: " << script.cycle_count << " cycles, " << script.bytes.size() << " bytes -> "
            << args.Value("-o")
            << (scenario.link.source == hal::RunOperatorSource::kLive ? " (operator: live frames)" : "") << "\n";
  return 0;
}

tools::sim::RunInputs Inputs(const tools::CliArgs& args, const tools::sim::Scenario& scenario, std::uint64_t seed) {
  tools::sim::RunInputs in;
  in.image = tools::ReadBinaryFile(args.Value("--tables"));
  const std::uint32_t machine_id = MachineId(args);
  in.script = tools::sim::CompileRunScript(scenario, machine_id, KUm(args), seed);
  in.scenario_name = scenario.name;
  in.period_s = scenario.period_s;
  in.expected_machine_id = machine_id;
  return in;
}

volatile std::sig_atomic_t g_stop = 0;
extern "C" void RequestStop(int) { g_stop = 1; }

int Run(const tools::CliArgs& args) {
  const bool live = args.Flag("--live");
  for (const char* flag : {"--port", "--reply-port", "--duration-s", "--telemetry-port"}) {
    if (!live && args.Has(flag)) throw tools::ToolError("command line", flag, "only with --live");
  }
  tools::sim::Scenario scenario = LoadScenarioWithOptions(args);
  if (live) MakeLive(args, scenario);
  tools::sim::RunInputs in = Inputs(args, scenario, Seed(args));
  in.collect_tlm = args.Has("--tlm");
  hal::host::UdpOperatorLink udp;
  tools::sim::TelemetrySender telemetry;
  if (args.Has("--telemetry-port")) {
    const auto port = static_cast<std::uint16_t>(args.Number("--telemetry-port", 0, 1, 65535));
    const std::string error = telemetry.Open(port);
    if (!error.empty()) throw tools::ToolError("command line", "--telemetry-port", error);
    in.on_telemetry = [&telemetry](const core::TelemetryRecord& t) { telemetry.Send(t); };
  }
  if (live) {
    const auto port = static_cast<std::uint16_t>(args.Number("--port", 47000, 0, 65535));
    const std::string error = udp.Open(port);
    if (!error.empty()) throw tools::ToolError("command line", "--port", error);
    if (args.Has("--reply-port")) udp.ReplyTo(static_cast<std::uint16_t>(args.Number("--reply-port", 0, 1, 65535)));
    std::signal(SIGINT, RequestStop);
    std::signal(SIGTERM, RequestStop);
    in.transport = &udp;
    in.real_time = true;
    in.stop = &g_stop;
    std::cout << "live: listening for operator frames on UDP 127.0.0.1:" << udp.port() << " for "
              << in.script.cycle_count * scenario.period_s << " s (Ctrl-C ends it)" << std::endl;
  }
  const tools::sim::RunResult result = tools::sim::RunSimulation(in);
  if (live) {
    std::cout << "live: " << udp.datagrams() << " datagrams received (" << udp.oversize() << " oversize), "
              << udp.return_frames() << " return frames sent" << std::endl;
  }
  if (args.Has("--tlm")) {
    std::string text;
    for (const auto& l : result.tlm_lines) text += l + "\n";
    tools::WriteFileAtomically(args.Value("--tlm"), text);
  }
  const std::string out_dir = args.ValueOr("--out", "");
  tools::sim::ReportOptions options;
  options.out_dir = out_dir;
  options.site_path = args.ValueOr("--site", "");
  options.quiet = args.Flag("--quiet");
  options.min_target_fraction = scenario.min_target_fraction;
  const tools::sim::RunReport report = tools::sim::ReportRun(result, options);
  if (!options.quiet) std::cout << report.text;
  if (!result.tables_valid) {
    std::cerr << "stickslip-sim: tables refused: " << result.tables_error
              << "; the machine stayed in the safe state for the whole run\n";
    return 3;
  }
  if (args.Flag("--check") && !report.Passed()) {
    std::cerr << "stickslip-sim: check failed (see the summary above)\n";
    return 1;
  }
  if (args.Flag("--check-safety") && !report.SafetyPassed()) {
    std::cerr << "stickslip-sim: safety check failed (see the summary above)\n";
    return 1;
  }
  return 0;
}

int Sweep(const tools::CliArgs& args) {
  tools::sim::Scenario scenario = LoadScenarioWithOptions(args);
  scenario.error.direction_deg = args.Number("--direction-deg", 30, 0, 90);
  scenario.error.magnitude = args.Number("--magnitude", 0.5, 0, 1);
  const int seeds = static_cast<int>(args.Number("--seeds", 20, 1, 100000));
  const auto first = static_cast<std::uint64_t>(args.Number("--first-seed", 1, 1, 9.0e15));
  tools::sim::SweepReport sweep;
  for (int i = 0; i < seeds; ++i) {
    const std::uint64_t seed = first + static_cast<std::uint64_t>(i);
    const tools::sim::RunResult result = tools::sim::RunSimulation(Inputs(args, scenario, seed));
    if (!result.tables_valid) {
      std::cerr << "stickslip-sim: tables refused: " << result.tables_error << "\n";
      return 3;
    }
    tools::sim::ReportOptions options;
    options.site_path = args.Value("--site");
    options.quiet = true;
    options.pictures = false;
    options.min_target_fraction = scenario.min_target_fraction;
    sweep.Add(seed, tools::sim::ReportRun(result, options));
    std::cerr << "\rseed " << (i + 1) << "/" << seeds << std::flush;
  }
  std::cerr << "\n";
  const std::string text = sweep.Text(scenario);
  std::cout << text;
  if (args.Has("--out")) {
    std::filesystem::create_directories(args.Value("--out"));
    tools::WriteFileAtomically(args.Value("--out") + "/sweep.md", text);
    tools::WriteFileAtomically(args.Value("--out") + "/sweep.json", sweep.Json(scenario));
  }
  if (args.Flag("--check") && !sweep.AllPassed()) return 1;
  if (args.Flag("--check-safety") && !sweep.AllPassed(true)) return 1;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return tools::GuardedMain("stickslip-sim", 2, [&] {
    const std::string cmd = argc > 1 ? argv[1] : "";
    if (cmd.empty() || cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << kUsage;
      return cmd.empty() ? 2 : 0;
    }
    for (int i = 2; i < argc; ++i) {
      if (std::string(argv[i]) == "--help") {
        std::cout << kUsage;
        return 0;
      }
    }
    if (cmd == "run") {
      return Run(tools::CliArgs(argc, argv, 2,
                                {"--tables", "--scenario", "--machine", "--machine-id", "--site", "--out", "--seed",
                                 "--k", "--tlm", "--slide", "--port", "--reply-port", "--duration-s", "--approach-band",
                                 "--warning-band", "--telemetry-port"},
                                {"--quiet", "--check", "--check-safety", "--live"}));
    }
    if (cmd == "compile") {
      return Compile(tools::CliArgs(argc, argv, 2,
                                    {"--scenario", "--machine", "--machine-id", "-o", "--seed", "--k", "--slide",
                                     "--duration-s", "--approach-band", "--warning-band"},
                                    {"--live"}));
    }
    if (cmd == "sweep") {
      return Sweep(tools::CliArgs(
          argc, argv, 2,
          {"--tables", "--scenario", "--machine", "--machine-id", "--site", "--seeds", "--first-seed",
           "--direction-deg", "--magnitude", "--out", "--k", "--slide", "--approach-band", "--warning-band"},
          {"--check", "--check-safety"}));
    }
    throw tools::ToolError("command line", cmd, "unknown command; expected run, compile or sweep (see --help)");
  });
}
