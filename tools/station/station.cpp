#include "tools/station/station.hpp"

#include <iostream>

#include <nlohmann/json.hpp>

#include "tools/common/tool_error.hpp"
#include "tools/station/telemetry_decode.hpp"

namespace tools::station {

namespace asio = boost::asio;
using Clock = std::chrono::steady_clock;

namespace {

constexpr auto kSendPeriod = std::chrono::milliseconds(20);     // 50 Hz
constexpr auto kStatusPeriod = std::chrono::milliseconds(100);  // the panels' return frame
constexpr auto kSoilPeriod = std::chrono::milliseconds(250);
constexpr auto kConsolePeriod = std::chrono::milliseconds(20);  // a board's console file, read as it grows
constexpr auto kSamplePeriod = std::chrono::milliseconds(20);   // the view's live moments, at most
constexpr std::size_t kMaxPendingSoil = 10'000;                 // moments waiting for the soil

}  // namespace

std::uint64_t MonotonicUs() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(Clock::now().time_since_epoch()).count());
}

Station::Station(asio::io_context& io, const StationOptions& options, const StationData& data)
    : data_(data),
      commands_(options.station_id, options.machine_id != 0 ? options.machine_id : data.machine.machine_id()),
      send_timer_(io),
      status_timer_(io),
      soil_timer_(io),
      console_timer_(io),
      telemetry_socket_(io) {
  WebHandlers handlers;
  handlers.api = [this](const std::string& path) { return Api(path); };
  handlers.on_message = [this](WebClient& c, const std::string& text) { OnPageMessage(c, text); };
  handlers.on_close = [this](WebClient& c) { commands_.Stop(c.id()); };
  web_ = std::make_unique<WebServer>(io, options.http_port, options.web_root, std::move(handlers));
  const asio::ip::udp::endpoint local(asio::ip::make_address_v4("127.0.0.1"), options.telemetry_port);
  boost::system::error_code ec;
  telemetry_socket_.open(local.protocol(), ec);
  if (!ec) telemetry_socket_.bind(local, ec);
  if (ec) {
    throw std::runtime_error("cannot listen for telemetry on UDP 127.0.0.1:" + std::to_string(options.telemetry_port) +
                             ": " + ec.message() + " (pick another with --telemetry-port, or 0)");
  }
  if (data.site) {
    try {
      soil_.emplace(*data.site, data.machine);
    } catch (const ToolError&) {
      // Already said at start-up (LoadStationData): the view goes without soil.
    }
  }
  if (!options.board_tlm_path.empty()) console_.emplace(options.board_tlm_path);
  if (options.has_peer) {
    link_ = options.tcp ? link::ConnectCobsTcp(io, options.peer) : link::ConnectUdp(io, options.peer);
  }
}

void Station::Start() {
  start_ = Clock::now();
  if (link_) {
    link_->Start([this](const std::uint8_t* bytes, std::size_t size) { OnReturn(bytes, size); });
    SendSlot(0);
  }
  ReceiveTelemetry();
  StatusTick();
  SoilTick();
  if (console_) ConsoleTick();
}

// Slot k is due at start + k periods; a slot missed by more than a period
// is skipped: the controller wants the newest command, not a burst.
void Station::SendSlot(std::uint64_t slot) {
  std::uint8_t frame[core::link::kCommandFrameBytes];
  if (commands_.NextFrame(MonotonicUs(), frame)) link_->Send(frame, sizeof frame);
  std::uint64_t next = slot + 1;
  const auto due_now = static_cast<std::uint64_t>((Clock::now() - start_) / kSendPeriod);
  if (due_now > next) next = due_now;
  send_timer_.expires_at(start_ + kSendPeriod * static_cast<std::int64_t>(next));
  send_timer_.async_wait([this, next](const boost::system::error_code& ec) {
    if (!ec) SendSlot(next);
  });
}

void Station::OnReturn(const std::uint8_t* bytes, std::size_t size) {
  core::link::ReturnFrame frame{};
  if (core::link::DecodeReturnFrame(bytes, size, frame) != core::link::FrameVerdict::kOk) {
    ++returns_refused_;
    return;
  }
  ++returns_good_;
  last_return_ = frame;
  last_return_us_ = MonotonicUs();
}

void Station::ReceiveTelemetry() {
  telemetry_socket_.async_receive(asio::buffer(telemetry_buffer_),
                                  [this](const boost::system::error_code& ec, std::size_t size) {
                                    if (ec == asio::error::operation_aborted) return;
                                    if (!ec) OnTelemetry(size);
                                    ReceiveTelemetry();
                                  });
}

void Station::OnTelemetry(std::size_t size) {
  Telemetry t;
  if (!DecodeTelemetry(telemetry_buffer_.data(), size, t)) {
    ++telemetry_refused_;
    return;
  }
  ShowTelemetry(t, false);
}

// send_now: the page gets this moment whatever the last one's age (the
// newest of a burst read from a board's console).
void Station::ShowTelemetry(const Telemetry& t, bool send_now) {
  ++telemetry_records_;
  const ViewSample sample = FromTelemetry(t, data_.machine.link_count());
  if (soil_ && soil_pending_.size() < kMaxPendingSoil) soil_pending_.push_back(sample);
  const auto now = Clock::now();
  if ((!send_now && now - last_sample_sent_ < kSamplePeriod) || web_->client_count() == 0) return;
  last_sample_sent_ = now;
  nlohmann::json j = SampleJson(sample, data_.machine);
  j["type"] = "sample";
  web_->Broadcast(j.dump(), true);
}

void Station::ConsoleTick() {
  const std::vector<Telemetry> records = console_->Poll();
  for (std::size_t i = 0; i < records.size(); ++i) ShowTelemetry(records[i], i + 1 == records.size());
  console_timer_.expires_after(kConsolePeriod);
  console_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) ConsoleTick();
  });
}

void Station::OnPageMessage(WebClient& client, const std::string& text) {
  OperatorInput input = commands_.input();
  bool stop = false;
  const std::string error = ParsePageMessage(text, input, stop);
  if (stop) {
    commands_.Stop(client.id());
    return;
  }
  if (!error.empty()) {
    // Counted and answered, never acted on: the commands stop as if the page had gone quiet.
    ++page_errors_;
    client.Send(nlohmann::json{{"type", "error"}, {"what", "page message refused: " + error}}.dump(), true);
    return;
  }
  commands_.OnInput(input, MonotonicUs(), client.id());
}

void Station::StatusTick() {
  if (web_->client_count() > 0) {
    const OperatorInput& in = commands_.input();
    const core::OperatorCommand cmd = CommandOf(in);
    nlohmann::json j = {{"type", "status"},
                        {"sending", commands_.sending()},
                        {"frames_sent", commands_.frames_sent()},
                        {"send_errors", link_ ? link_->stats().send_errors : 0},
                        {"stream_closed", link_ ? link_->stats().stream_closed : false},
                        {"returns", returns_good_},
                        {"returns_refused", returns_refused_},
                        {"telemetry", telemetry_records_},
                        {"telemetry_refused", telemetry_refused_ + (console_ ? console_->refused() : 0)},
                        {"page_errors", page_errors_},
                        {"command", {cmd.reach, cmd.swing, cmd.lift, cmd.curl}},
                        {"deadman", in.deadman},
                        {"ack", in.acknowledge}};
    if (last_return_) {
      const core::link::ReturnFrame& r = *last_return_;
      nlohmann::json cl = nlohmann::json::array();
      for (std::size_t l = 0; l < data_.machine.link_count() && l < core::kMaxLinks; ++l) {
        cl.push_back(r.link_clearance_um[l] * 1e-3);
      }
      const core::link::LinkCounters& c = r.counters;
      j["ret"] = {{"age_ms", static_cast<double>(MonotonicUs() - last_return_us_) * 1e-3},
                  {"status", StatusName(static_cast<std::uint8_t>(r.status))},
                  {"fault", FaultName(static_cast<std::uint8_t>(r.fault))},
                  {"ls", LinkStateText(static_cast<std::uint8_t>(r.link_state))},
                  {"seq", r.last_sequence},
                  {"cl", cl},
                  {"cmin", r.manipulator_clearance_um * 1e-3},
                  {"link_age_ms", r.last_good_age_us == 0xFFFFFFFFu ? nlohmann::json(nullptr)
                                                                    : nlohmann::json(r.last_good_age_us * 1e-3)},
                  {"ctr",
                   {c.good, c.corruption, c.repetition, c.loss, c.wrong_order, c.insertion, c.delay, c.masquerade,
                    c.addressing}}};
    }
    web_->Broadcast(j.dump(), true);
  }
  status_timer_.expires_after(kStatusPeriod);
  status_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) StatusTick();
  });
}

void Station::SoilTick() {
  if (soil_ && !soil_pending_.empty()) {
    try {
      nlohmann::json cells = soil_->Advance(soil_pending_);
      if (!cells.empty()) web_->Broadcast(nlohmann::json{{"type", "soil"}, {"cells", std::move(cells)}}.dump(), false);
    } catch (const ToolError& e) {
      std::cerr << "stickslip-station: the soil stops being cut in the view: " << e.what() << "\n";
      soil_.reset();
    }
    soil_pending_.clear();
  }
  soil_timer_.expires_after(kSoilPeriod);
  soil_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) SoilTick();
  });
}

std::optional<HttpReply> Station::Api(const std::string& path) const {
  if (path == "config") return HttpReply{"application/json", data_.config_json};
  if (path == "site.gltf" && !data_.site_gltf.empty()) return HttpReply{"model/gltf+json", data_.site_gltf};
  if (path == "replay" && !data_.replay_json.empty()) return HttpReply{"application/json", data_.replay_json};
  return std::nullopt;
}

}  // namespace tools::station
