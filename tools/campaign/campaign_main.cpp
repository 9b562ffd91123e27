// stickslip-campaign: one seeded, noisy closed-loop dig per call, printed as
// one tab-separated line. tools/campaign/campaign.sh runs many of them on all
// cores (or many machines) and aggregates the lines into a report.
#include <iostream>
#include <string>

#include "tools/common/tool_main.hpp"
#include "tools/campaign/dig.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/cli_args.hpp"
#include "tools/common/tool_error.hpp"

namespace {

constexpr const char* kUsage = R"(stickslip-campaign: seeded, noisy closed-loop digs for the campaign

usage:
  stickslip-campaign dig --stencil NAME --tables T.img --scenario S.json --machine M.json --site SITE.json
                         --seed N [--direction-deg D] [--magnitude M] [--noise-deg X] [--lag-min-s A]
                         [--lag-max-s B] [--duration-spread F] [--scenario-out FILE]
      Runs the scenario once with operator error up to ±D° (30) in direction and ±M (0.5) in magnitude,
      encoder noise drawn in [0, X]° (0.02), plant lag drawn in [A, B] s (0.03 .. 0.10) and every phase's
      duration scaled by 1 ± F (0.2), all from seed N; prints one line (columns: see "header").
      --scenario-out writes the noisy scenario: stickslip-sim run --scenario FILE replays the dig.
  stickslip-campaign header
      Prints the names of the columns.

exit codes: 0 the dig ran (its verdicts are in the line); 2 bad input.
)";

int Dig(const tools::CliArgs& args) {
  tools::campaign::DigInputs in;
  in.stencil = args.Value("--stencil");
  in.tables = args.Value("--tables");
  in.scenario = args.Value("--scenario");
  in.machine = args.Value("--machine");
  in.site = args.Value("--site");
  in.seed = static_cast<std::uint64_t>(args.Number("--seed", 0, 1, 9.0e15));
  if (!args.Has("--seed")) throw tools::ToolError("command line", "--seed", "required option missing");
  in.noise.direction_deg = args.Number("--direction-deg", in.noise.direction_deg, 0, 90);
  in.noise.magnitude = args.Number("--magnitude", in.noise.magnitude, 0, 1);
  in.noise.noise_deg_max = args.Number("--noise-deg", in.noise.noise_deg_max, 0, 1);
  in.noise.lag_min_s = args.Number("--lag-min-s", in.noise.lag_min_s, 0, 1);
  in.noise.lag_max_s = args.Number("--lag-max-s", in.noise.lag_max_s, 0, 1);
  in.noise.duration_spread = args.Number("--duration-spread", in.noise.duration_spread, 0, 0.9);
  if (in.noise.lag_max_s < in.noise.lag_min_s) {
    throw tools::ToolError("command line", "--lag-max-s", "expected at least --lag-min-s");
  }
  if (in.stencil.empty() || in.stencil.find_first_of("\t\n/") != std::string::npos) {
    throw tools::ToolError("command line", "--stencil", "expected a name without tabs, line breaks or '/'");
  }
  if (args.Has("--scenario-out")) {
    const auto noisy = tools::campaign::Randomise(tools::sim::LoadScenario(in.scenario), in.seed, in.noise);
    tools::WriteFileAtomically(args.Value("--scenario-out"), tools::campaign::NoisyScenarioJson(in.scenario, noisy));
  }
  std::cout << tools::campaign::TsvLine(tools::campaign::RunDig(in)) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return tools::GuardedMain("stickslip-campaign", 2, [&] {
    const std::string cmd = argc > 1 ? argv[1] : "";
    if (cmd.empty() || cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << kUsage;
      return cmd.empty() ? 2 : 0;
    }
    if (cmd == "header") {
      std::cout << tools::campaign::TsvHeader() << "\n";
      return 0;
    }
    if (cmd == "dig") {
      return Dig(tools::CliArgs(
          argc, argv, 2,
          {"--stencil", "--tables", "--scenario", "--machine", "--site", "--seed", "--direction-deg", "--magnitude",
           "--noise-deg", "--lag-min-s", "--lag-max-s", "--duration-spread", "--scenario-out"},
          {}));
    }
    throw tools::ToolError("command line", cmd, "unknown command; expected dig or header (see --help)");
  });
}
