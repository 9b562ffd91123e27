// stickslip-link-campaign: the operator link's proofs on the simulated
// station (tools/sim/simulated_station.hpp), with reports in markdown and JSON.
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

#include "tools/common/tool_main.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/cli_args.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/link_campaign/loss_phases.hpp"
#include "tools/link_campaign/lossy_digs.hpp"

namespace {

constexpr const char* kUsage = R"(stickslip-link-campaign: the operator link under loss, on a simulated station

usage:
  stickslip-link-campaign loss-phases --tables T.img --scenario S.json [--runs N] [--seed N]
        [--outage-from-s A] [--outage-to-s B] [--latency-ms L] [--jitter-max-ms J] [--send-interval-ms I]
        [--out DIR]
      N (1000) short runs of the scenario, each with the station on a random send phase, a jitter bound drawn in
      [0, J] ms (10) over a fixed latency L ms (5), sending every I ms (20), and a total outage at a time drawn in
      [A, B] s (0.5 .. 1.5). Checks that every run reaches the safe state with link_timeout within the timeout plus
      one period of the last good frame and holds from there on. Writes DIR/loss-phases.{md,json} (default out/link).
  stickslip-link-campaign lossy --reference DIR --tables-dir DIR [--stencils corner,trench,wave]
        [--rates-percent 0,1,10,30] [--seeds N] [--seed N] [--latency-ms L] [--jitter-ms J] [--ack-frames F]
        [--out DIR]
      The reference digs (DIR/scenarios/paper-S.json, DIR/sites/paper-S.json, tables-dir/paper-S.img) with the
      station losing each frame at each rate, N station seeds (10) per stencil and rate; on a link fault its operator
      acknowledges at neutral for F frames (5), then resumes. Writes DIR/lossy.{md,json}.

exit codes: 0 every check held; 1 a run failed a check (the report says which); 2 bad input.
)";

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

void Write(const std::string& dir, const std::string& name, const std::string& text) {
  std::filesystem::create_directories(dir);
  tools::WriteFileAtomically(dir + "/" + name, text);
}

int LossPhases(const tools::CliArgs& args) {
  using namespace tools::link_campaign;
  PhaseCampaign c;
  c.runs = static_cast<std::uint32_t>(args.Number("--runs", c.runs, 1, 1000000));
  c.seed = static_cast<std::uint64_t>(args.Number("--seed", 1, 1, 9.0e15));
  c.outage_from_s = args.Number("--outage-from-s", c.outage_from_s, 0.1, 60);
  c.outage_to_s = args.Number("--outage-to-s", c.outage_to_s, c.outage_from_s, 60);
  c.latency_s = args.Number("--latency-ms", c.latency_s * 1e3, 0, 1000) * 1e-3;
  c.jitter_max_s = args.Number("--jitter-max-ms", c.jitter_max_s * 1e3, 0, 1000) * 1e-3;
  c.send_interval_s = args.Number("--send-interval-ms", c.send_interval_s * 1e3, 1, 1000) * 1e-3;
  const LinkSetup setup = LoadSetup(args.Value("--tables"));
  const PhaseCampaignResult r = RunLossPhases(setup, tools::sim::LoadScenario(args.Value("--scenario")), c);
  const std::string out = args.ValueOr("--out", "out/link");
  const std::string md = PhaseMarkdown(r);
  Write(out, "loss-phases.md", md);
  Write(out, "loss-phases.json", PhaseJson(r));
  std::cout << md;
  return r.failures == 0 ? 0 : 1;
}

int Lossy(const tools::CliArgs& args) {
  using namespace tools::link_campaign;
  LossyCampaign c;
  c.seeds = static_cast<std::uint32_t>(args.Number("--seeds", c.seeds, 1, 100000));
  c.seed = static_cast<std::uint64_t>(args.Number("--seed", 1, 1, 9.0e15));
  c.latency_s = args.Number("--latency-ms", c.latency_s * 1e3, 0, 1000) * 1e-3;
  c.jitter_s = args.Number("--jitter-ms", c.jitter_s * 1e3, 0, 1000) * 1e-3;
  c.ack_frames = static_cast<std::uint32_t>(args.Number("--ack-frames", c.ack_frames, 1, 1000));
  if (args.Has("--rates-percent")) {
    c.rates.clear();
    for (const std::string& item : SplitCommas(args.Value("--rates-percent"))) {
      std::size_t used = 0;
      double p = -1;
      try {
        p = std::stod(item, &used);
      } catch (...) {
        used = 0;
      }
      if (used != item.size() || !(p >= 0 && p <= 100)) {
        throw tools::ToolError("command line", "--rates-percent",
                               "expected comma-separated percentages in [0, 100], found \"" + item + "\"");
      }
      c.rates.push_back(p / 100);
    }
  }
  const std::string ref = args.Value("--reference"), tables = args.Value("--tables-dir");
  std::vector<LossyStencil> stencils;
  for (const std::string& s : SplitCommas(args.ValueOr("--stencils", "corner,trench,wave"))) {
    if (s != "corner" && s != "trench" && s != "wave") {
      throw tools::ToolError("command line", "--stencils", "expected corner, trench or wave, found \"" + s + "\"");
    }
    stencils.push_back({s, tables + "/paper-" + s + ".img", ref + "/scenarios/paper-" + s + ".json",
                        ref + "/sites/paper-" + s + ".json"});
  }
  const std::vector<LossyDig> digs = RunLossyDigs(stencils, c);
  const std::string out = args.ValueOr("--out", "out/link");
  const std::string md = LossyMarkdown(c, digs);
  Write(out, "lossy.md", md);
  Write(out, "lossy.json", LossyJson(c, digs));
  std::cout << md;
  return AllSafe(digs) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return tools::GuardedMain("stickslip-link-campaign", 2, [&] {
    const std::string cmd = argc > 1 ? argv[1] : "";
    if (cmd.empty() || cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << kUsage;
      return cmd.empty() ? 2 : 0;
    }
    if (cmd == "loss-phases") {
      return LossPhases(
          tools::CliArgs(argc, argv, 2,
                         {"--tables", "--scenario", "--runs", "--seed", "--outage-from-s", "--outage-to-s",
                          "--latency-ms", "--jitter-max-ms", "--send-interval-ms", "--out"},
                         {}));
    }
    if (cmd == "lossy") {
      return Lossy(tools::CliArgs(argc, argv, 2,
                                  {"--reference", "--tables-dir", "--stencils", "--rates-percent", "--seeds", "--seed",
                                   "--latency-ms", "--jitter-ms", "--ack-frames", "--out"},
                                  {}));
    }
    throw tools::ToolError("command line", cmd, "unknown command; expected loss-phases or lossy (see --help)");
  });
}
