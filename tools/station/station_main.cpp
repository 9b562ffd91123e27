// stickslip-station: the operator station. Serves the page on 127.0.0.1,
// makes the link's command frames from the page's input and shows the
// machine from its return frames and telemetry (docs/station.md).
#include <csignal>
#include <iostream>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>

#include "tools/common/tool_error.hpp"
#include "tools/station/station.hpp"

namespace {

int Run(const tools::station::StationOptions& options) {
  const std::unique_ptr<tools::station::StationData> data = tools::station::LoadStationData(options);
  boost::asio::io_context io;
  tools::station::Station station(io, options, *data);
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&io](const boost::system::error_code&, int) { io.stop(); });
  station.Start();
  std::cout << "station: page at http://127.0.0.1:" << station.http_port() << "/" << std::endl;
  std::cout << "station: telemetry on UDP 127.0.0.1:" << station.telemetry_port() << std::endl;
  if (!options.board_tlm_path.empty()) {
    std::cout << "station: telemetry from the board's console " << options.board_tlm_path << std::endl;
  }
  if (options.has_peer) {
    std::cout << "station: command frames to " << (options.tcp ? "tcp " : "udp ")
              << tools::link::FormatLinkAddress(options.peer.address, options.peer.port) << std::endl;
  } else {
    std::cout << "station: no --udp or --tcp: replay only" << std::endl;
  }
  io.run();
  std::cout << "station: stopped" << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    for (int i = 1; i < argc; ++i) {
      if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
        std::cout << tools::station::kStationUsage;
        return 0;
      }
    }
    return Run(tools::station::ParseStationOptions(argc, argv));
  } catch (const tools::ToolError& e) {
    std::cerr << "stickslip-station: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "stickslip-station: " << e.what() << "\n";
    return 1;
  }
}
