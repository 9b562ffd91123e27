// stickslip-operator: a scripted operator station. Sends command frames at a
// fixed rate over UDP or a COBS-framed TCP stream, logs every return frame.
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>

#include "core/link/link_frame.hpp"
#include "tools/common/tool_main.hpp"
#include "tools/common/cli_args.hpp"
#include "tools/link/frame_link.hpp"
#include "tools/link/operator_options.hpp"
#include "tools/link/return_log.hpp"

namespace {

namespace asio = boost::asio;
using tools::link::OperatorOptions;
using Clock = std::chrono::steady_clock;

std::uint64_t MonotonicUs() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(Clock::now().time_since_epoch()).count());
}

class OperatorSession {
 public:
  OperatorSession(asio::io_context& io, tools::link::FrameLink& link, const OperatorOptions& options,
                  std::ofstream* log)
      : io_(io), link_(link), options_(options), log_(log), timer_(io), signals_(io, SIGINT, SIGTERM) {}

  void Start() {
    link_.Start([this](const std::uint8_t* bytes, std::size_t size) { OnReturn(bytes, size); });
    signals_.async_wait([this](const boost::system::error_code& ec, int) {
      if (!ec) Finish(std::chrono::milliseconds(0));
    });
    start_ = Clock::now();
    SendSlot(0);
  }

  const tools::link::ReturnTotals& totals() const { return totals_; }

 private:
  // Slot k is due at start + k periods. A slot missed by more than a period
  // (the host was busy) is skipped, not caught up: the controller wants the
  // newest command, not a burst of old ones.
  void SendSlot(std::uint64_t slot) {
    const double elapsed_s = static_cast<double>(slot) / options_.rate_hz;
    core::link::CommandFrame frame{options_.script.CommandAt(elapsed_s), ++sequence_, options_.source_id,
                                   options_.destination_id, MonotonicUs()};
    std::uint8_t bytes[core::link::kCommandFrameBytes];
    core::link::EncodeCommandFrame(frame, bytes);
    link_.Send(bytes, sizeof bytes);
    ++totals_.frames_sent;
    std::uint64_t next = slot + 1;
    const auto late = Clock::now() - start_;
    const auto due_now = static_cast<std::uint64_t>(late / options_.period);
    if (due_now > next) next = due_now;
    if (next >= options_.slot_count) {
      Finish(options_.linger);
      return;
    }
    timer_.expires_at(start_ + options_.period * static_cast<std::int64_t>(next));
    timer_.async_wait([this, next](const boost::system::error_code& ec) {
      if (!ec && !finishing_) SendSlot(next);
    });
  }

  // Waits `linger` for the answers to the last frames, then stops.
  void Finish(std::chrono::milliseconds linger) {
    if (finishing_) {
      if (linger.count() == 0) io_.stop();
      return;
    }
    finishing_ = true;
    timer_.cancel();
    timer_.expires_after(linger);
    timer_.async_wait([this](const boost::system::error_code&) { io_.stop(); });
  }

  void OnReturn(const std::uint8_t* bytes, std::size_t size) {
    const std::uint64_t now_us = MonotonicUs();
    core::link::ReturnFrame frame{};
    const core::link::FrameVerdict verdict = totals_.Take(bytes, size, frame);
    if (log_ != nullptr) {
      *log_ << tools::link::ReturnFrameJsonLine(now_us, bytes, size, verdict, frame) << '\n';
      log_->flush();
    }
  }

  asio::io_context& io_;
  tools::link::FrameLink& link_;
  const OperatorOptions& options_;
  std::ofstream* log_;
  asio::steady_timer timer_;
  asio::signal_set signals_;
  Clock::time_point start_;
  std::uint32_t sequence_ = 0;  // the first frame sent is 1
  bool finishing_ = false;
  tools::link::ReturnTotals totals_;
};

int Run(const OperatorOptions& options) {
  std::ofstream log;
  if (!options.log_path.empty()) {
    log.open(options.log_path, std::ios::out | std::ios::trunc);
    if (!log) throw tools::ToolError(options.log_path, "", "cannot open the log for writing");
  }
  asio::io_context io;
  std::unique_ptr<tools::link::FrameLink> link =
      options.tcp ? tools::link::ConnectCobsTcp(io, options.peer) : tools::link::ConnectUdp(io, options.peer);
  OperatorSession session(io, *link, options, options.log_path.empty() ? nullptr : &log);
  session.Start();
  io.run();
  link->Drain(io, std::chrono::milliseconds(500));
  // Frames the socket refused (ICMP port unreachable: nothing listening yet) are not lost silently.
  std::cout << "stickslip-operator: " << session.totals().SummaryLine() << " send_errors=" << link->stats().send_errors
            << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return tools::GuardedMain("stickslip-operator", 1, [&] {
    if (tools::WantsHelp(argc, argv)) {
      std::cout << tools::link::kOperatorUsage;
      return 0;
    }
    return Run(tools::link::ParseOperatorOptions(argc, argv));
  });
}
