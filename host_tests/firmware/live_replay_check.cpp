// The host half of the live link's proof: replays into the host simulation
// exactly the frames a board received live, at the cycles it received them
// (its "RXF <cycle> <hex>" and "RXE <cycle> overrun" lines), runs the
// firmware's own loop on the host HAL (as host_tlm.cpp does), and checks
//  - every TLM line of the board equals the host's, bit for bit;
//  - every return frame the station received equals the host's of the same
//    cycle (the board sends one a cycle to its last; the station, connected
//    after boot, holds the tail);
//  - the link counters of the last cycle are what the station injected, and
//    the board's deframer counted what the station's bytes predict;
//  - the link timed out within its timeout plus one cycle of the last good
//    frame, once the station stopped.
//
//   stickslip-fw-live-check --tables T.img --script RUN.bin --board-log LOG --returns FILE --expect FILE
//
// Exit code 0 when all hold, 1 when one fails (each failure is printed), 2 on bad input.
#include <cstdint>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/cycle/telemetry_codec.hpp"
#include "firmware/controller_loop.hpp"
#include "hal/hal.hpp"
#include "hal/host/host_backend.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/cli_args.hpp"
#include "tools/common/tool_error.hpp"

namespace {

using Bytes = std::vector<std::uint8_t>;

std::string Hex(const std::uint8_t* bytes, std::size_t size) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < size; ++i) {
    s += kHex[bytes[i] >> 4];
    s += kHex[bytes[i] & 15];
  }
  return s;
}

Bytes FromHex(const std::string& hex, const std::string& where) {
  if (hex == "-") return {};
  if (hex.size() % 2 != 0 || hex.size() > 2 * core::link::kReceiveBufferBytes) {
    throw tools::ToolError(where, "RXF", "expected at most 64 bytes of hex, found \"" + hex + "\"");
  }
  Bytes out;
  for (std::size_t i = 0; i < hex.size(); i += 2)
    out.push_back(static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
  return out;
}

// One thing the board's transport gave in a cycle: a frame, or a fault.
struct Received {
  std::uint32_t cycle;
  bool fault;
  Bytes bytes;
};

struct BoardLog {
  std::vector<Received> received;
  std::vector<std::string> tlm;
  std::map<std::string, long> link_uart;  // the "LINK UART k=v ..." summary
};

BoardLog ReadBoardLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw tools::ToolError(path, "", "cannot read the board's log");
  BoardLog log;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::istringstream words(line);
    std::string tag;
    words >> tag;
    const std::string where = path + ":" + std::to_string(n);
    if (tag == "TLM") log.tlm.push_back(line);
    if (tag == "RXF" || tag == "RXE") {
      std::uint32_t cycle = 0;
      std::string what;
      if (!(words >> cycle >> what)) throw tools::ToolError(where, tag, "expected \"" + tag + " <cycle> <hex>\"");
      log.received.push_back({cycle, tag == "RXE", tag == "RXF" ? FromHex(what, where) : Bytes{}});
    }
    if (line.rfind("LINK UART ", 0) == 0) {
      std::string kv;
      while (words >> kv) {
        const std::size_t eq = kv.find('=');
        if (eq != std::string::npos) log.link_uart[kv.substr(0, eq)] = std::stol(kv.substr(eq + 1));
      }
    }
  }
  return log;
}

std::map<std::string, long> ReadExpect(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw tools::ToolError(path, "", "cannot read the station's expectations");
  std::map<std::string, long> out;
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t eq = line.find('=');
    if (eq != std::string::npos) out[line.substr(0, eq)] = std::stol(line.substr(eq + 1));
  }
  return out;
}

// Serves the board's receptions at their cycles; keeps the host's return frames.
class ReplayTransport final : public hal::host::OperatorTransport {
 public:
  explicit ReplayTransport(const std::vector<Received>& schedule) : schedule_(schedule) {}

  core::Status Receive(std::uint32_t cycle, std::uint64_t, std::uint8_t (&buffer)[core::link::kReceiveBufferBytes],
                       std::size_t& size) override {
    size = 0;
    while (next_ < schedule_.size() && schedule_[next_].cycle < cycle) ++next_, ++missed_;  // never, if the loops agree
    if (next_ >= schedule_.size() || schedule_[next_].cycle != cycle) return core::Status::kUnavailable;
    const Received& r = schedule_[next_++];
    if (r.fault) return core::Status::kDataLoss;
    for (std::size_t i = 0; i < r.bytes.size(); ++i) buffer[i] = r.bytes[i];
    size = r.bytes.size();
    return core::Status::kOk;
  }
  core::Status Send(std::uint32_t, const std::uint8_t (&frame)[core::link::kReturnFrameBytes]) override {
    returns.push_back(Hex(frame, sizeof(frame)));
    return core::Status::kOk;
  }

  std::vector<std::string> returns;
  std::size_t unserved() const { return schedule_.size() - next_ + missed_; }

 private:
  const std::vector<Received>& schedule_;
  std::size_t next_ = 0;
  std::size_t missed_ = 0;
};

struct Checker {
  int failures = 0;
  void Expect(bool ok, const std::string& what) {
    std::cout << (ok ? "ok: " : "FAIL: ") << what << "\n";
    if (!ok) ++failures;
  }
};

void CompareTelemetry(const BoardLog& board, const std::vector<std::string>& host, Checker& c) {
  std::size_t first_diff = 0;
  while (first_diff < board.tlm.size() && first_diff < host.size() && board.tlm[first_diff] == host[first_diff]) {
    ++first_diff;
  }
  const bool equal = board.tlm.size() == host.size() && first_diff == host.size();
  c.Expect(equal && host.size() > 100, "every TLM line equal: board " + std::to_string(board.tlm.size()) + ", host " +
                                           std::to_string(host.size()) + " lines");
  if (!equal && first_diff < board.tlm.size() && first_diff < host.size()) {
    std::cout << "  first difference, cycle " << first_diff << "\n  board: " << board.tlm[first_diff]
              << "\n  host : " << host[first_diff] << "\n";
  }
}

void CompareReturnFrames(const std::vector<std::string>& station, const std::vector<std::string>& host, long steps,
                         Checker& c) {
  bool equal = !station.empty() && station.size() <= host.size();
  const std::size_t offset = equal ? host.size() - station.size() : 0;
  std::size_t first_diff = station.size();
  for (std::size_t i = 0; equal && i < station.size(); ++i) {
    if (station[i] != host[offset + i]) {
      first_diff = i;
      equal = false;
    }
  }
  c.Expect(equal && static_cast<long>(station.size()) >= steps,
           "every return frame the station received (" + std::to_string(station.size()) + ", cycles " +
               std::to_string(offset) + ".." + std::to_string(host.size() - 1) + ") equals the host's of its cycle");
  if (first_diff < station.size() && offset + first_diff < host.size()) {
    std::cout << "  first difference, cycle " << offset + first_diff << "\n  board: " << station[first_diff]
              << "\n  host : " << host[offset + first_diff] << "\n";
  }
}

void CheckCounters(const std::vector<core::TelemetryRecord>& records, const std::map<std::string, long>& e,
                   const BoardLog& board, Checker& c) {
  const core::link::LinkCounters& k = records.back().link.counters;
  auto eq = [&c](const char* what, long got, long want) {
    c.Expect(got == want, std::string(what) + " " + std::to_string(got) + ", expected " + std::to_string(want));
  };
  eq("corruption", k.corruption, e.at("corruption"));
  eq("repetition", k.repetition, e.at("repetition"));
  eq("addressing", k.addressing, e.at("addressing"));
  eq("good + delay (every good frame sent)", long{k.good} + k.delay, e.at("good"));
  eq("masquerade + wrong order + insertion", long{k.masquerade} + k.wrong_order + k.insertion, 0);
  c.Expect(k.loss <= k.delay,
           "loss " + std::to_string(k.loss) + " only where a frame came too late (" + std::to_string(k.delay) + ")");
  eq("RXF lines (payloads the board's deframer completed)", static_cast<long>(board.received.size()), e.at("payloads"));
  for (const char* key : {"dropped", "oversize", "cut"}) {
    const auto it = board.link_uart.find(key);
    eq((std::string("LINK UART ") + key).c_str(), it == board.link_uart.end() ? -1 : it->second, e.at(key));
  }
  const auto overruns = board.link_uart.find("overruns");
  eq("LINK UART overruns", overruns == board.link_uart.end() ? -1 : overruns->second, 0);
}

void CheckTimeout(const std::vector<core::TelemetryRecord>& records, std::uint32_t timeout_cycles, Checker& c) {
  std::size_t last_good = 0;
  for (std::size_t i = 1; i < records.size(); ++i) {
    if (records[i].link.counters.good != records[i - 1].link.counters.good) last_good = i;
  }
  std::size_t timed_out = last_good + 1;
  while (timed_out < records.size() && records[timed_out].link.state != core::link::LinkState::kTimedOut) ++timed_out;
  const bool found = last_good > 0 && timed_out < records.size();
  c.Expect(
      found && timed_out - last_good <= timeout_cycles + 1 && records[timed_out].fault == core::FaultCode::kLinkTimeout,
      "link_timeout latched in cycle " + std::to_string(timed_out) + ", " + std::to_string(timed_out - last_good) +
          " cycles after the last good frame (at most " + std::to_string(timeout_cycles + 1) + ")");
  c.Expect(records.back().fault == core::FaultCode::kLinkTimeout, "the run ends with link_timeout latched");
  std::size_t running = 0;
  for (std::size_t i = 0; i < last_good; ++i) running += records[i].status == core::CycleStatus::kRunning ? 1 : 0;
  c.Expect(running > 0, std::to_string(running) + " of the " + std::to_string(last_good) +
                            " cycles up to the last good frame ran (the acknowledgement cleared the boot timeout)");
}

int Run(const tools::CliArgs& args) {
  const BoardLog board = ReadBoardLog(args.Value("--board-log"));
  const std::map<std::string, long> expect = ReadExpect(args.Value("--expect"));
  for (const char* key :
       {"steps", "good", "repetition", "addressing", "payloads", "corruption", "dropped", "oversize", "cut"}) {
    if (expect.count(key) == 0) throw tools::ToolError(args.Value("--expect"), key, "missing");
  }
  std::vector<std::string> station;
  {
    std::ifstream in(args.Value("--returns"));
    for (std::string line; std::getline(in, line);) station.push_back(line);
  }

  ReplayTransport replay(board.received);
  std::vector<std::string> host_tlm;
  std::vector<core::TelemetryRecord> records;
  hal::host::HostRun run;
  run.table_image = tools::ReadBinaryFile(args.Value("--tables"));
  run.run_script = tools::ReadBinaryFile(args.Value("--script"));
  run.operator_transport = &replay;
  run.on_cycle = [&](const core::TelemetryRecord& record, const core::JointAngles&) {
    std::uint8_t bytes[core::kTelemetryBytes];
    char hex[2 * core::kTelemetryBytes + 1];
    core::EncodeTelemetry(record, bytes);
    core::TelemetryToHex(bytes, hex);
    host_tlm.push_back(std::string("TLM ") + hex);
    records.push_back(record);
  };
  if (hal::host::Configure(run) != core::Status::kOk) {
    throw tools::ToolError(args.Value("--script"), "", hal::host::ConfigureError());
  }
  static_cast<void>(firmware::RunController());

  Checker c;
  c.Expect(!board.received.empty() && replay.unserved() == 0, std::to_string(board.received.size()) +
                                                                  " receptions replayed, each at its cycle (" +
                                                                  std::to_string(replay.unserved()) + " not)");
  CompareTelemetry(board, host_tlm, c);
  CompareReturnFrames(station, replay.returns, expect.at("steps"), c);
  if (records.empty()) return 1;
  CheckCounters(records, expect, board, c);
  const core::ControllerConfig& config = hal::host::EffectiveConfig();
  core::link::LinkConfig link{};
  hal::AdjustLinkConfig(link);
  CheckTimeout(records, link.timeout_us / config.period_us, c);
  std::cout << (c.failures == 0 ? "PASS" : "FAIL") << ": the live run replayed on the host\n";
  return c.failures == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(tools::CliArgs(argc, argv, 1, {"--tables", "--script", "--board-log", "--returns", "--expect"}, {}));
  } catch (const tools::ToolError& e) {
    std::cerr << "stickslip-fw-live-check: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "stickslip-fw-live-check: " << e.what() << "\n";
    return 2;
  }
}
