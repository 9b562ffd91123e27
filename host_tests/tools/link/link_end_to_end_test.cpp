// The operator tool, the proxy and a fake controller (core::link's monitor
// behind a socket in the test) on loopback: what the proxy says it injected
// is what the monitor counted, and the controller's answers reach the
// operator's log. Nothing here depends on timing: the monitor's delay and
// timeout rules are set far beyond any stall, the counts compared exactly
// are waited for, and answers still in flight when a tool stops only make
// "at most" comparisons smaller.
#include <gtest/gtest.h>

#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "fake_controller.hpp"

namespace {

namespace fs = std::filesystem;
using link_test::ChildProcess;
using link_test::FakeController;
using std::chrono::seconds;

constexpr auto kGenerous = std::chrono::minutes(2);

class LinkEndToEnd : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("stickslip_link_e2e_" + std::to_string(::getpid()) + "_" + info->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string PathOf(const std::string& name) const { return (dir_ / name).string(); }

  // Starts the proxy and returns the port it listens on, from its first line.
  static std::string ProxyPort(ChildProcess& proxy) {
    const std::string line = proxy.ReadLine(kGenerous);
    const std::string marker = "listening on 127.0.0.1:";
    const std::size_t at = line.find(marker);
    if (at == std::string::npos) return "";
    return line.substr(at + marker.size(), line.find(' ', at + marker.size()) - at - marker.size());
  }

  // Runs the operator to its end; returns its summary line.
  std::string RunOperator(const std::vector<std::string>& target, const std::string& log) {
    std::vector<std::string> args = target;
    for (const char* a : {"--destination-id", "0x1234ABCD", "--duration-s", "3", "--rate-hz", "50", "--lift", "-500"})
      args.push_back(a);
    args.push_back("--log");
    args.push_back(log);
    ChildProcess op(STICKSLIP_OPERATOR_BIN, args);
    EXPECT_EQ(op.Wait(kGenerous), 0) << op.output();
    return op.output();
  }

  static std::uint64_t SummaryField(const std::string& summary, const std::string& key) {
    const std::size_t at = summary.find(key + "=");
    if (at == std::string::npos) return 0;
    return std::stoull(summary.substr(at + key.size() + 1));
  }

  // Every log line is a good return frame from the fake controller.
  std::uint64_t CheckLog(const std::string& path) const {
    std::ifstream in(path);
    std::string line;
    std::uint64_t lines = 0;
    while (std::getline(in, line)) {
      const nlohmann::json j = nlohmann::json::parse(line);
      EXPECT_EQ(j.at("verdict"), "ok") << line;
      EXPECT_EQ(j.at("machine_id"), "0x1234ABCD") << line;
      EXPECT_EQ(j.at("status_name"), "running") << line;
      EXPECT_EQ(j.at("manipulator_clearance_um"), 1500000) << line;
      EXPECT_EQ(j.at("raw").get<std::string>().size(), 200u) << line;
      ++lines;
    }
    return lines;
  }

  fs::path dir_;
};

TEST_F(LinkEndToEnd, InjectedFaultsAreWhatTheMonitorCounts) {
  FakeController controller(FakeController::Transport::kUdp);
  ChildProcess proxy(STICKSLIP_LINK_PROXY_BIN,
                     {"--listen", "127.0.0.1:0", "--to-udp", "127.0.0.1:" + std::to_string(controller.port()), "--seed",
                      "7", "--corrupt", "0.1", "--masquerade", "0.1", "--misaddress", "0.1", "--duplicate", "0.1",
                      "--report", PathOf("report.json")});
  const std::string port = ProxyPort(proxy);
  ASSERT_FALSE(port.empty()) << proxy.output();
  const std::string summary = RunOperator({"--udp", "127.0.0.1:" + port}, PathOf("log.jsonl"));
  proxy.Signal(SIGTERM);
  ASSERT_EQ(proxy.Wait(kGenerous), 0) << proxy.output();

  std::ifstream report_file(PathOf("report.json"));
  const nlohmann::json report = nlohmann::json::parse(report_file);
  const core::link::LinkCounters& c = controller.counters();
  const std::uint64_t sent = SummaryField(summary, "frames_sent");
  const std::uint64_t frames_in = report.at("frames_in").get<std::uint64_t>();
  const std::uint64_t frames_out = report.at("frames_out").get<std::uint64_t>();
  ASSERT_GT(frames_in, 50u) << summary;
  EXPECT_LE(frames_in, sent);
  EXPECT_EQ(frames_out, frames_in + report.at("duplicated").get<std::uint64_t>());
  ASSERT_TRUE(controller.WaitForFrames(frames_out, kGenerous));
  controller.Stop();
  EXPECT_EQ(controller.frames_received(), frames_out);
  EXPECT_EQ(c.corruption, report.at("corrupted").get<std::uint64_t>());
  EXPECT_EQ(c.masquerade, report.at("masqueraded").get<std::uint64_t>());
  EXPECT_EQ(c.addressing, report.at("misaddressed").get<std::uint64_t>());
  EXPECT_EQ(c.repetition, report.at("duplicated").get<std::uint64_t>());
  for (const char* k : {"corrupted", "masqueraded", "misaddressed", "duplicated"}) {
    EXPECT_GT(report.at(k).get<std::uint64_t>(), 0u) << k << " never fired: the test would prove nothing";
  }
  EXPECT_EQ(c.good + c.corruption + c.masquerade + c.addressing + c.repetition, controller.frames_received());

  // The answers came back through the proxy to the operator, and into its log.
  const std::uint64_t returned = SummaryField(summary, "return_frames_received");
  EXPECT_GT(returned, 0u) << summary;
  EXPECT_LE(returned, report.at("return_frames_out").get<std::uint64_t>());
  EXPECT_LE(report.at("return_frames_out").get<std::uint64_t>(), report.at("return_frames_in").get<std::uint64_t>());
  EXPECT_LE(report.at("return_frames_in").get<std::uint64_t>(), controller.returns_sent());
  EXPECT_EQ(SummaryField(summary, "bad_return_frames"), 0u) << summary;
  EXPECT_EQ(CheckLog(PathOf("log.jsonl")), returned);
  EXPECT_NE(summary.find("last_status=running last_fault=none"), std::string::npos) << summary;
  EXPECT_NE(summary.find(" send_errors=0"), std::string::npos) << summary;
}

TEST_F(LinkEndToEnd, OperatorOverTheCobsStreamIsCountedGoodInOrder) {
  FakeController controller(FakeController::Transport::kCobsTcp);
  const std::string summary =
      RunOperator({"--tcp", "127.0.0.1:" + std::to_string(controller.port())}, PathOf("log.jsonl"));
  const std::uint64_t sent = SummaryField(summary, "frames_sent");
  ASSERT_GT(sent, 0u) << summary;
  ASSERT_TRUE(controller.WaitForFrames(sent, kGenerous));  // a stream loses nothing
  controller.Stop();
  EXPECT_EQ(controller.counters().good, sent);
  EXPECT_EQ(controller.last_sequence(), sent);  // 1, 2, ... and nothing refused
  EXPECT_EQ(controller.counters().loss, 0u);
  const std::uint64_t returned = SummaryField(summary, "return_frames_received");
  EXPECT_GT(returned, 0u) << summary;
  EXPECT_LE(returned, controller.returns_sent()) << summary;
  EXPECT_EQ(CheckLog(PathOf("log.jsonl")), returned);
}

TEST_F(LinkEndToEnd, ProxyToACobsStreamCorruptsWhatItSays) {
  FakeController controller(FakeController::Transport::kCobsTcp);
  ChildProcess proxy(STICKSLIP_LINK_PROXY_BIN,
                     {"--listen", "127.0.0.1:0", "--to-tcp", "127.0.0.1:" + std::to_string(controller.port()), "--seed",
                      "3", "--corrupt", "0.2", "--report", PathOf("report.json")});
  const std::string port = ProxyPort(proxy);
  ASSERT_FALSE(port.empty()) << proxy.output();
  const std::string summary = RunOperator({"--udp", "127.0.0.1:" + port}, PathOf("log.jsonl"));
  proxy.Signal(SIGINT);
  ASSERT_EQ(proxy.Wait(kGenerous), 0) << proxy.output();
  std::ifstream report_file(PathOf("report.json"));
  const nlohmann::json report = nlohmann::json::parse(report_file);
  ASSERT_TRUE(controller.WaitForFrames(report.at("frames_out").get<std::uint64_t>(), kGenerous));
  controller.Stop();
  EXPECT_GT(report.at("corrupted").get<std::uint64_t>(), 0u);
  EXPECT_EQ(controller.counters().corruption, report.at("corrupted").get<std::uint64_t>());
  EXPECT_EQ(controller.counters().good + controller.counters().corruption,
            report.at("frames_out").get<std::uint64_t>());
  EXPECT_GT(SummaryField(summary, "return_frames_received"), 0u) << summary;
}

}  // namespace
