#include "tools/station/station_options.hpp"

#include "tools/common/cli_args.hpp"

#ifndef STICKSLIP_STATION_WEB_DIR
#define STICKSLIP_STATION_WEB_DIR "tools/station/web"
#endif

namespace tools::station {

const char* const kStationUsage = R"(stickslip-station: the operator station, a page in the browser

usage:
  stickslip-station --tables T.img [--udp HOST:PORT | --tcp HOST:PORT] [--machine-id ID] [--station-id ID]
                    [--telemetry-port P] [--http-port H] [--site SITE.json] [--replay FILE] [--k METRES]
                    [--board-tlm FILE] [--web DIR]

  --tables T.img       the controller's table image: the machine's spheres and kinematics for the view
  --udp HOST:PORT      command frames as UDP datagrams (stickslip-sim run --live --port PORT)
  --tcp HOST:PORT      COBS-framed frames on a TCP stream (a QEMU board, tools/dev qemu --live)
                       (neither: replay only, no commands are sent)
  --machine-id ID      the frames' destination (default: the table image's machine ID)
  --station-id ID      the frames' source (default 0x53544E31, the scenarios' default)
  --telemetry-port P   UDP port on 127.0.0.1 for the live telemetry (stickslip-sim --telemetry-port P);
                       default 47001, 0 picks a free one
  --http-port H        the page on http://127.0.0.1:H/ (default 47080, 0 picks a free one)
  --board-tlm FILE     a board's console as QEMU writes it (-serial file:FILE on UART0): its TLM lines,
                       read as the file grows, are the live telemetry (a board has no --telemetry-port)
  --site SITE.json     the site: obstacles, stencils and soil in the view
  --replay FILE        a recorded run for the page's replay: a log.csv of stickslip-sim, or TLM lines
  --k METRES           the clearance bars' k (default: the table image's suggested k)
  --web DIR            the page's folder (default: the source tree's tools/station/web)

The station sends a command frame every 20 ms while the page has the focus and holds input, and
none otherwise: the controller's link timeout then stops the machine. Ctrl-C ends it.
Exit codes: 0 done; 1 a socket could not be opened; 2 bad input.
)";

StationOptions ParseStationOptions(int argc, char** argv) {
  const CliArgs args(argc, argv, 1,
                     {"--tables", "--udp", "--tcp", "--machine-id", "--station-id", "--telemetry-port", "--http-port",
                      "--site", "--replay", "--k", "--web", "--board-tlm"},
                     {});
  StationOptions o;
  o.tables_path = args.Value("--tables");
  if (args.Has("--udp") && args.Has("--tcp")) {
    throw ToolError("command line", "--udp", "give at most one of --udp HOST:PORT or --tcp HOST:PORT");
  }
  o.has_peer = args.Has("--udp") || args.Has("--tcp");
  o.tcp = args.Has("--tcp");
  if (o.has_peer) {
    const char* option = o.tcp ? "--tcp" : "--udp";
    o.peer = link::ParseLinkAddress(args.Value(option), option, false);
  }
  if (args.Has("--machine-id")) o.machine_id = link::ParseLinkId(args.Value("--machine-id"), "--machine-id");
  if (args.Has("--station-id")) o.station_id = link::ParseLinkId(args.Value("--station-id"), "--station-id");
  o.telemetry_port = static_cast<std::uint16_t>(args.Number("--telemetry-port", 47001, 0, 65535));
  o.http_port = static_cast<std::uint16_t>(args.Number("--http-port", 47080, 0, 65535));
  o.web_root = args.ValueOr("--web", STICKSLIP_STATION_WEB_DIR);
  o.site_path = args.ValueOr("--site", "");
  o.replay_path = args.ValueOr("--replay", "");
  o.board_tlm_path = args.ValueOr("--board-tlm", "");
  o.k_m = args.Number("--k", 0, 0.001, 10);
  if (!args.positional().empty()) {
    throw ToolError("command line", args.positional().front(), "unexpected argument (options start with --)");
  }
  return o;
}

}  // namespace tools::station
