// The station at run time, on one io_context thread: the page's WebSocket,
// the command frames every 20 ms, the return frames, and the live telemetry
// (stickslip-sim --telemetry-port), with the soil cut as it comes.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/steady_timer.hpp>

#include "core/link/link_frame.hpp"
#include "tools/link/frame_link.hpp"
#include "tools/station/operator_input.hpp"
#include "tools/station/soil_view.hpp"
#include "tools/station/station_data.hpp"
#include "tools/station/tlm_follow.hpp"
#include "tools/station/web_server.hpp"

namespace tools::station {

class Station {
 public:
  Station(boost::asio::io_context& io, const StationOptions& options, const StationData& data);
  void Start();
  std::uint16_t http_port() const { return web_->port(); }
  std::uint16_t telemetry_port() const { return telemetry_socket_.local_endpoint().port(); }

 private:
  void SendSlot(std::uint64_t slot);
  void OnReturn(const std::uint8_t* bytes, std::size_t size);
  void ReceiveTelemetry();
  void OnTelemetry(std::size_t size);
  void ShowTelemetry(const Telemetry& t, bool send_now);
  void ConsoleTick();
  void OnPageMessage(WebClient& client, const std::string& text);
  void StatusTick();
  void SoilTick();
  std::optional<HttpReply> Api(const std::string& path) const;

  const StationData& data_;
  std::unique_ptr<WebServer> web_;
  std::unique_ptr<link::FrameLink> link_;
  CommandSource commands_;
  boost::asio::steady_timer send_timer_, status_timer_, soil_timer_, console_timer_;
  std::chrono::steady_clock::time_point start_;

  boost::asio::ip::udp::socket telemetry_socket_;
  std::vector<std::uint8_t> telemetry_buffer_ = std::vector<std::uint8_t>(link::kMaxDatagramBytes);
  std::uint64_t telemetry_records_ = 0, telemetry_refused_ = 0;
  std::optional<TlmFollower> console_;  // --board-tlm: a board's console file
  std::chrono::steady_clock::time_point last_sample_sent_{};
  std::optional<SoilView> soil_;
  std::vector<ViewSample> soil_pending_;

  std::optional<core::link::ReturnFrame> last_return_;
  std::uint64_t last_return_us_ = 0;
  std::uint64_t returns_good_ = 0, returns_refused_ = 0;
  std::uint64_t page_errors_ = 0;
};

std::uint64_t MonotonicUs();

}  // namespace tools::station
