// stickslip-link-proxy: sits between an operator station and a controller,
// forwards command frames with seeded faults (fault_injector.hpp) and the
// controller's return frames back unchanged, and reports what it did.
#include <chrono>
#include <csignal>
#include <deque>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>

#include "tools/common/tool_main.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/tool_error.hpp"
#include "tools/link/fault_injector.hpp"
#include "tools/link/frame_link.hpp"
#include "tools/link/proxy_options.hpp"
#include "tools/link/proxy_report.hpp"

namespace {

namespace asio = boost::asio;
using Clock = std::chrono::steady_clock;
using tools::link::FrameLink;
using tools::link::ProxyOptions;

class ProxySession {
 public:
  ProxySession(asio::io_context& io, tools::link::UdpListenLink& upstream, FrameLink& downstream,
               const ProxyOptions& options)
      : io_(io),
        upstream_(upstream),
        downstream_(downstream),
        options_(options),
        injector_(options.injector),
        delay_timer_(io),
        stop_timer_(io),
        signals_(io, SIGINT, SIGTERM) {}

  void Start() {
    upstream_.Start([this](const std::uint8_t* b, std::size_t n) { OnCommand(b, n); });
    downstream_.Start([this](const std::uint8_t* b, std::size_t n) { OnReturn(b, n); });
    signals_.async_wait([this](const boost::system::error_code& ec, int) {
      if (!ec) Stop();
    });
    if (options_.duration_s) {
      stop_timer_.expires_after(std::chrono::microseconds(static_cast<std::int64_t>(*options_.duration_s * 1e6)));
      stop_timer_.async_wait([this](const boost::system::error_code& ec) {
        if (!ec) Stop();
      });
    }
  }

  std::string Report() const {
    return tools::link::ProxyReportJson(options_.injector, injector_.counts(), counts_, upstream_.stats(),
                                        downstream_.stats());
  }

 private:
  void OnCommand(const std::uint8_t* bytes, std::size_t size) {
    if (stopped_) return;
    for (tools::link::Outgoing& out : injector_.OnCommand(bytes, size)) {
      if (out.delay_ms != 0 && delayed_.size() >= tools::link::kMaxDelayedFrames) {
        ++counts_.delay_queue_full;
        out.delay_ms = 0;
      }
      if (out.delay_ms == 0) {
        downstream_.Send(out.bytes.data(), out.bytes.size());
        continue;
      }
      // One delay for every frame: release times come in arrival order.
      delayed_.emplace_back(Clock::now() + std::chrono::milliseconds(out.delay_ms), std::move(out.bytes));
      if (delayed_.size() == 1) ArmDelayTimer();
    }
  }

  void ArmDelayTimer() {
    delay_timer_.expires_at(delayed_.front().first);
    delay_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (ec) return;
      while (!delayed_.empty() && delayed_.front().first <= Clock::now()) SendFirstDelayed();
      if (!delayed_.empty()) ArmDelayTimer();
    });
  }

  void SendFirstDelayed() {
    downstream_.Send(delayed_.front().second.data(), delayed_.front().second.size());
    delayed_.pop_front();
  }

  void OnReturn(const std::uint8_t* bytes, std::size_t size) {
    ++counts_.return_frames_in;
    if (!upstream_.has_sender()) ++counts_.returns_without_sender;
    upstream_.Send(bytes, size);
  }

  // Every frame still held goes out now, so frames out = in - dropped + duplicated.
  void Stop() {
    if (stopped_) return;
    stopped_ = true;
    delay_timer_.cancel();
    stop_timer_.cancel();
    signals_.cancel();
    while (!delayed_.empty()) SendFirstDelayed();
    for (const tools::link::Outgoing& out : injector_.Flush()) downstream_.Send(out.bytes.data(), out.bytes.size());
    io_.stop();
  }

  asio::io_context& io_;
  tools::link::UdpListenLink& upstream_;
  FrameLink& downstream_;
  const ProxyOptions& options_;
  tools::link::FaultInjector injector_;
  tools::link::ProxyCounts counts_;
  std::deque<std::pair<Clock::time_point, std::vector<std::uint8_t>>> delayed_;
  asio::steady_timer delay_timer_;
  asio::steady_timer stop_timer_;
  asio::signal_set signals_;
  bool stopped_ = false;
};

int Run(const ProxyOptions& options) {
  asio::io_context io;
  tools::link::UdpListenLink upstream(io, options.listen);
  std::unique_ptr<FrameLink> downstream = options.to_tcp ? tools::link::ConnectCobsTcp(io, options.downstream)
                                                         : tools::link::ConnectUdp(io, options.downstream);
  ProxySession session(io, upstream, *downstream, options);
  session.Start();
  // The first line says where to send: with --listen ...:0 the port is the system's choice.
  std::cout << "stickslip-link-proxy: listening on "
            << tools::link::FormatLinkAddress(options.listen.address, upstream.local_port()) << " (UDP), forwarding to "
            << tools::link::FormatLinkAddress(options.downstream.address, options.downstream.port)
            << (options.to_tcp ? " (TCP, COBS)" : " (UDP)") << std::endl;
  io.run();
  downstream->Drain(io, std::chrono::milliseconds(1000));
  const std::string report = session.Report();
  // The file first (stdout may be a pipe whose reader has gone); stdout still
  // gets the counts if the file cannot be written.
  try {
    if (!options.report_path.empty()) tools::WriteFileAtomically(options.report_path, report + "\n");
  } catch (const tools::ToolError&) {
    std::cout << report << std::endl;
    throw;
  }
  std::cout << report << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return tools::GuardedMain("stickslip-link-proxy", 1, [&] {
    if (tools::WantsHelp(argc, argv)) {
      std::cout << tools::link::kProxyUsage;
      return 0;
    }
    return Run(tools::link::ParseProxyOptions(argc, argv));
  });
}
