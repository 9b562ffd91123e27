#include "tools/link/proxy_options.hpp"

#include <cmath>
#include <cstdint>

#include "tools/common/cli_args.hpp"

namespace tools::link {

const char* const kProxyUsage = R"(stickslip-link-proxy: a fault-injecting proxy for the Stickslip operator link

usage:
  stickslip-link-proxy --listen HOST:PORT (--to-udp HOST:PORT | --to-tcp HOST:PORT)
                       [--seed N] [--drop R] [--corrupt R] [--masquerade R] [--misaddress R]
                       [--duplicate R] [--reorder R] [--delay R --delay-ms D]
                       [--duration-s S] [--report FILE]

  --listen HOST:PORT   UDP, where the operator station sends (port 0: any free port)
  --to-udp HOST:PORT   the controller, one frame per datagram (stickslip-sim --live)
  --to-tcp HOST:PORT   the controller as a COBS-framed TCP stream (a QEMU board's serial port)
  --seed N             the fault generator's seed (default 1): the same seed and the same frames in
                       give the same frames out
  rates R in [0, 1], drawn for each command frame in this order (docs/link-tools.md):
  --drop R             not forwarded
  --corrupt R          1..3 bits flipped, CRC left wrong
  --masquerade R       source ID changed, CRC recomputed
  --misaddress R       destination ID changed, CRC recomputed
                       (at most one of these three per frame: the first that fires)
  --duplicate R        sent twice (only frames the three above left intact)
  --reorder R          held back, sent after the next forwarded frame
  --delay R            held --delay-ms D milliseconds (default 100, 1..60000)
  --duration-s S       stop after S seconds (default: run until SIGINT or SIGTERM)
  --report FILE        the JSON summary (also printed on stdout at exit)

Return frames go back, unchanged, to the address the last command frame came from.
Exit codes: 0 done; 1 a socket could not be opened; 2 bad input.
)";

namespace {

std::uint64_t ParseSeed(const std::string& text) {
  std::uint64_t v = 0;
  bool ok = !text.empty() && text.size() <= 20;
  for (const char c : text) {
    if (!ok) break;
    const auto d = static_cast<std::uint64_t>(c - '0');
    ok = c >= '0' && c <= '9' && v <= (UINT64_MAX - d) / 10;
    v = v * 10 + d;
  }
  if (!ok) throw ToolError("command line", "--seed", "expected a decimal integer in [0, 2^64), found \"" + text + "\"");
  return v;
}

LinkAddress Downstream(const CliArgs& args, bool& to_tcp) {
  if (args.Has("--to-udp") == args.Has("--to-tcp")) {
    throw ToolError("command line", "--to-udp", "give exactly one of --to-udp HOST:PORT or --to-tcp HOST:PORT");
  }
  to_tcp = args.Has("--to-tcp");
  const char* option = to_tcp ? "--to-tcp" : "--to-udp";
  return ParseLinkAddress(args.Value(option), option, false);
}

}  // namespace

ProxyOptions ParseProxyOptions(int argc, char** argv) {
  const CliArgs args(argc, argv, 1,
                     {"--listen", "--to-udp", "--to-tcp", "--seed", "--drop", "--corrupt", "--masquerade",
                      "--misaddress", "--duplicate", "--reorder", "--delay", "--delay-ms", "--duration-s", "--report"},
                     {});
  if (!args.positional().empty()) {
    throw ToolError("command line", args.positional().front(), "unexpected argument (see --help)");
  }
  ProxyOptions o;
  o.listen = ParseLinkAddress(args.Value("--listen"), "--listen", true);
  o.downstream = Downstream(args, o.to_tcp);
  const bool same_port = o.listen.port != 0 && o.listen.port == o.downstream.port;
  if (!o.to_tcp && same_port && (o.listen.address == o.downstream.address || o.listen.address.is_unspecified())) {
    // Every frame sent would come back as a new command frame, duplicates doubling: a loop.
    throw ToolError("command line", "--to-udp", "is the --listen address: the proxy would send to itself");
  }
  if (args.Has("--seed")) o.injector.seed = ParseSeed(args.Value("--seed"));
  FaultRates& r = o.injector.rates;
  r.drop = args.Number("--drop", 0, 0, 1);
  r.corrupt = args.Number("--corrupt", 0, 0, 1);
  r.masquerade = args.Number("--masquerade", 0, 0, 1);
  r.misaddress = args.Number("--misaddress", 0, 0, 1);
  r.duplicate = args.Number("--duplicate", 0, 0, 1);
  r.reorder = args.Number("--reorder", 0, 0, 1);
  r.delay = args.Number("--delay", 0, 0, 1);
  ValidateRates(r);
  if (args.Has("--delay-ms") && !args.Has("--delay")) {
    throw ToolError("command line", "--delay-ms", "only with --delay R (the share of frames to delay)");
  }
  o.injector.delay_ms = static_cast<std::uint32_t>(std::llround(args.Number("--delay-ms", 100, 1, 60000)));
  if (args.Has("--duration-s")) o.duration_s = args.Number("--duration-s", 0, 0.01, 86400);
  o.report_path = args.ValueOr("--report", "");
  return o;
}

}  // namespace tools::link
