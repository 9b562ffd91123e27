#include "tools/link/operator_options.hpp"

#include <algorithm>
#include <cmath>

#include "core/link/link_frame.hpp"
#include "tools/common/cli_args.hpp"

namespace tools::link {

const char* const kOperatorUsage = R"(stickslip-operator: a scripted operator station for the Stickslip link

usage:
  stickslip-operator (--udp HOST:PORT | --tcp HOST:PORT) --destination-id ID
                     [--script FILE | --reach N --swing N --lift N --curl N --acknowledge]
                     [--duration-s S] [--rate-hz F] [--source-id ID] [--log FILE] [--linger-ms MS]

  --udp HOST:PORT      one command frame per datagram (stickslip-sim --live, the link proxy)
  --tcp HOST:PORT      COBS-framed frames on a TCP stream (a QEMU board's -serial tcp:...,server)
  --destination-id ID  the machine ID (of its table image): 0x hex or decimal; required
  --source-id ID       this station's ID (default 0x53544E31)
  --script FILE        JSON phases [{"duration_s": 1, "reach": 0, "swing": 0, "lift": -500, "curl": 0,
                       "acknowledge": false}, ...]; axes per mille in [-1000, 1000]; neutral after the end
  --reach/--swing/--lift/--curl N, --acknowledge
                       a constant command instead of a script (per mille; default 0)
  --duration-s S       how long to send, at most 86400 (default: the script's length; required
                       without a script)
  --rate-hz F          command frames per second (default 50, 1..1000)
  --log FILE           every return frame as one JSON line (time, fields, raw hex)
  --linger-ms MS       after the last command, wait this long for answers (default 300)

Prints one summary line at the end. Exit codes: 0 done; 1 the link could not be opened; 2 bad input.
)";

namespace {

std::int16_t PerMille(const CliArgs& args, const std::string& name) {
  const double limit = core::link::kAxisLimitPerMille;
  const double v = args.Number(name, 0, -limit, limit);
  if (v != std::floor(v)) {
    throw ToolError("command line", name,
                    "expected a whole number of per mille in [-1000, 1000], found " + args.Value(name));
  }
  return static_cast<std::int16_t>(v);
}

OperatorScript ConstantCommand(const CliArgs& args) {
  ScriptPhase phase;
  phase.command.reach = PerMille(args, "--reach");
  phase.command.swing = PerMille(args, "--swing");
  phase.command.lift = PerMille(args, "--lift");
  phase.command.curl = PerMille(args, "--curl");
  phase.command.acknowledge = args.Flag("--acknowledge");
  phase.duration_s = kMaxPhaseSeconds;
  return OperatorScript{{phase}};
}

void ReadPeer(const CliArgs& args, OperatorOptions& o) {
  if (args.Has("--udp") == args.Has("--tcp")) {
    throw ToolError("command line", "--udp", "give exactly one of --udp HOST:PORT or --tcp HOST:PORT");
  }
  o.tcp = args.Has("--tcp");
  const char* option = o.tcp ? "--tcp" : "--udp";
  o.peer = ParseLinkAddress(args.Value(option), option, false);
}

void ReadCommand(const CliArgs& args, OperatorOptions& o) {
  const bool constant = args.Has("--reach") || args.Has("--swing") || args.Has("--lift") || args.Has("--curl") ||
                        args.Flag("--acknowledge");
  if (args.Has("--script") && constant) {
    throw ToolError("command line", "--script", "give either --script or a constant command (--reach ...), not both");
  }
  o.script = args.Has("--script") ? LoadOperatorScript(args.Value("--script")) : ConstantCommand(args);
  if (!args.Has("--script") && !args.Has("--duration-s")) {
    throw ToolError("command line", "--duration-s", "required without a --script (how long to send)");
  }
}

}  // namespace

OperatorOptions ParseOperatorOptions(int argc, char** argv) {
  const CliArgs args(argc, argv, 1,
                     {"--udp", "--tcp", "--destination-id", "--source-id", "--script", "--reach", "--swing", "--lift",
                      "--curl", "--duration-s", "--rate-hz", "--log", "--linger-ms"},
                     {"--acknowledge"});
  if (!args.positional().empty()) {
    throw ToolError("command line", args.positional().front(), "unexpected argument (see --help)");
  }
  OperatorOptions o;
  ReadPeer(args, o);
  o.destination_id = ParseLinkId(args.Value("--destination-id"), "--destination-id");
  if (args.Has("--source-id")) o.source_id = ParseLinkId(args.Value("--source-id"), "--source-id");
  o.rate_hz = args.Number("--rate-hz", 50, 1, 1000);
  o.period = std::chrono::nanoseconds(std::llround(1e9 / o.rate_hz));
  ReadCommand(args, o);
  // At most a day, whatever the script's phases add up to: the slot times stay far inside their range.
  const double duration_s =
      std::min(args.Number("--duration-s", o.script.DurationS(), 0.001, kMaxPhaseSeconds), kMaxPhaseSeconds);
  o.slot_count = static_cast<std::uint64_t>(std::max(1.0, std::round(duration_s * o.rate_hz)));
  o.log_path = args.ValueOr("--log", "");
  o.linger = std::chrono::milliseconds(std::llround(args.Number("--linger-ms", 300, 0, 60000)));
  return o;
}

}  // namespace tools::link
