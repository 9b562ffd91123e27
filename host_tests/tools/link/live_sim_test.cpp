// The live simulator (stickslip-sim run --live) driven by the operator tool
// through the fault-injecting proxy, all on loopback in real time: the
// controller's telemetry counts exactly what the proxy injected in the
// classes that no scheduling delay can change (corruption, masquerade,
// addressing), the station sees the machine's return frames, the machine
// moves while good frames arrive, and it stops on the timeout when they
// end. Nothing asserts a duration: the machines are shared and noisy.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cctype>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "child_process.hpp"

namespace {

namespace fs = std::filesystem;
using link_test::ChildProcess;

constexpr auto kGenerous = std::chrono::minutes(2);

// The port after `marker` in `line`, or "".
std::string PortAfter(const std::string& line, const std::string& marker) {
  const std::size_t at = line.find(marker);
  if (at == std::string::npos) return "";
  std::size_t end = at + marker.size();
  while (end < line.size() && std::isdigit(static_cast<unsigned char>(line[end])) != 0) ++end;
  return line.substr(at + marker.size(), end - at - marker.size());
}

// The CSV log's rows as column name -> value.
std::vector<std::map<std::string, std::string>> ReadCsv(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string n; std::getline(header, n, ',');) names.push_back(n);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::stringstream fields(line);
    std::size_t i = 0;
    for (std::string f; std::getline(fields, f, ',') && i < names.size(); ++i) row[names[i]] = f;
    rows.push_back(row);
  }
  return rows;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string ReadMachineId() {
  std::ifstream in(STICKSLIP_FW_DATA_DIR "/demo.machine_id");
  std::string id;
  in >> id;
  return id;
}

TEST(LiveSimulator, DrivenThroughTheProxyCountsWhatWasInjectedAnswersAndStopsOnTheTimeout) {
  const fs::path dir = fs::temp_directory_path() / ("stickslip_live_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string machine_id = ReadMachineId();
  ChildProcess sim(STICKSLIP_SIM_BIN, {"run", "--live", "--port", "0", "--duration-s", "6", "--tables",
                                       STICKSLIP_FW_DATA_DIR "/demo.img", "--machine-id", machine_id, "--scenario",
                                       STICKSLIP_FW_SCENARIO, "--out", (dir / "sim").string(), "--quiet"});
  const std::string sim_port = PortAfter(sim.ReadLine(kGenerous), "UDP 127.0.0.1:");
  ASSERT_FALSE(sim_port.empty()) << sim.output();
  ChildProcess proxy(STICKSLIP_LINK_PROXY_BIN, {"--listen", "127.0.0.1:0", "--to-udp", "127.0.0.1:" + sim_port,
                                                "--seed", "11", "--corrupt", "0.04", "--masquerade", "0.04",
                                                "--misaddress", "0.04", "--report", (dir / "proxy.json").string()});
  const std::string proxy_port = PortAfter(proxy.ReadLine(kGenerous), "listening on 127.0.0.1:");
  ASSERT_FALSE(proxy_port.empty()) << proxy.output();
  // Acknowledge at neutral (the link starts timed out), then reach out; and
  // again, since a host that stalls the live run for 1.5 periods latches a
  // cycle overrun, as a late cycle on a board would.
  const fs::path script = dir / "operator.json";
  std::ofstream(script) << R"([{"duration_s": 0.3, "acknowledge": true}, {"duration_s": 0.4, "reach": 500},
                               {"duration_s": 0.2, "acknowledge": true}, {"duration_s": 0.4, "reach": 500},
                               {"duration_s": 0.2, "acknowledge": true}, {"duration_s": 0.5, "reach": 500}])";
  ChildProcess op(STICKSLIP_OPERATOR_BIN, {"--udp", "127.0.0.1:" + proxy_port, "--destination-id", machine_id,
                                           "--script", script.string(), "--log", (dir / "returns.jsonl").string()});
  ASSERT_EQ(op.Wait(kGenerous), 0) << op.output();
  proxy.Signal(SIGINT);
  ASSERT_EQ(proxy.Wait(kGenerous), 0) << proxy.output();
  ASSERT_EQ(sim.Wait(kGenerous), 0) << sim.output();

  const nlohmann::json report = nlohmann::json::parse(std::ifstream(dir / "proxy.json"));
  const auto rows = ReadCsv(dir / "sim" / "log.csv");
  ASSERT_FALSE(rows.empty());
  const auto& last = rows.back();
  EXPECT_GT(report.at("corrupted").get<int>() + report.at("masqueraded").get<int>(), 0) << "the seed injects faults";
  EXPECT_EQ(std::stoi(last.at("link_corruption")), report.at("corrupted").get<int>());
  EXPECT_EQ(std::stoi(last.at("link_masquerade")), report.at("masqueraded").get<int>());
  EXPECT_EQ(std::stoi(last.at("link_addressing")), report.at("misaddressed").get<int>());
  EXPECT_GE(std::stoi(last.at("link_good")), 20) << "of 100 frames, 88 forwarded intact";
  // It moved while the frames came, and the timeout stopped it after they ended.
  bool moved = false;
  for (const auto& r : rows) moved = moved || (r.at("status") == "running" && r.at("cmd_reach") == "500");
  EXPECT_TRUE(moved);
  // The link's own state, whichever fault latched first (a stalled host's
  // overrun may come before the timeout).
  EXPECT_EQ(last.at("link_state"), "timed_out");
  EXPECT_EQ(last.at("status"), "safe_state");
  EXPECT_TRUE(last.at("fault") == "link_timeout" || last.at("fault") == "cycle_overrun") << last.at("fault");
  // The station heard the machine: good return frames from this machine.
  std::ifstream returns(dir / "returns.jsonl");
  int good_returns = 0;
  for (std::string line; std::getline(returns, line);) {
    const nlohmann::json r = nlohmann::json::parse(line);
    if (r.at("verdict") == "ok") {
      ++good_returns;
      EXPECT_EQ(Lower(r.at("machine_id").get<std::string>()), Lower(machine_id));
    }
  }
  EXPECT_GE(good_returns, 10);
  fs::remove_all(dir);
}

}  // namespace
