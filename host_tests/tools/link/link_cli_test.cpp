// stickslip-operator and stickslip-link-proxy as a user meets them: every
// bad command line or script file is exit code 2 with a message naming the
// option or the field; a controller that is not there is exit code 1.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

#include "child_process.hpp"

namespace {

namespace fs = std::filesystem;
using link_test::Outcome;
using link_test::RunTool;
using Args = std::vector<std::string>;

Outcome Operator(const Args& args) { return RunTool(STICKSLIP_OPERATOR_BIN, args); }
Outcome Proxy(const Args& args) { return RunTool(STICKSLIP_LINK_PROXY_BIN, args); }

Args With(Args base, const Args& more) {
  base.insert(base.end(), more.begin(), more.end());
  return base;
}

// A port nothing listens on (the discard port may have a listener; a freshly closed one has none).
std::uint16_t ClosedTcpPort() {
  boost::asio::io_context io;
  boost::asio::ip::tcp::acceptor a(io, {boost::asio::ip::address_v4::loopback(), 0});
  return a.local_endpoint().port();
}

class LinkCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("stickslip_link_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  static void ExpectUsageError(const Outcome& o, const std::string& message) {
    EXPECT_EQ(o.exit_code, 2) << o.output;
    EXPECT_NE(o.output.find(message), std::string::npos) << "expected \"" << message << "\" in: " << o.output;
  }

  fs::path dir_;
  const Args base_{"--udp", "127.0.0.1:9", "--destination-id", "0x1234ABCD", "--duration-s", "0.1"};
};

TEST_F(LinkCli, HelpExitsZero) {
  EXPECT_EQ(Operator({"--help"}).exit_code, 0);
  EXPECT_EQ(Proxy({"--help"}).exit_code, 0);
}

TEST_F(LinkCli, OperatorBadCommandLines) {
  ExpectUsageError(Operator({}), "give exactly one of --udp HOST:PORT or --tcp HOST:PORT");
  ExpectUsageError(Operator(With(base_, {"--tcp", "127.0.0.1:9"})), "give exactly one of --udp");
  ExpectUsageError(Operator({"--udp", "127.0.0.1", "--destination-id", "1"}), "--udp: expected HOST:PORT");
  ExpectUsageError(Operator({"--udp", "127.0.0.1:70000", "--destination-id", "1"}), "--udp: expected HOST:PORT");
  ExpectUsageError(Operator({"--udp", "127.0.0.1:9", "--duration-s", "1"}),
                   "--destination-id: required option missing");
  ExpectUsageError(Operator({"--udp", "127.0.0.1:9", "--destination-id", "12ab", "--duration-s", "1"}),
                   "--destination-id: expected a 32-bit ID");
  ExpectUsageError(Operator(With(base_, {"--source-id", "0x1FFFFFFFF"})), "--source-id: expected a 32-bit ID");
  ExpectUsageError(Operator(With(base_, {"--lift", "1001"})), "--lift: expected a number in [-1000");
  ExpectUsageError(Operator(With(base_, {"--curl", "2.5"})), "--curl: expected a whole number");
  ExpectUsageError(Operator(With(base_, {"--rate-hz", "0"})), "--rate-hz: expected a number in [1");
  ExpectUsageError(Operator(With(base_, {"--duration-s", "-1"})), "--duration-s: expected a number");
  ExpectUsageError(Operator({"--udp", "127.0.0.1:9", "--destination-id", "1"}), "--duration-s: required without");
  ExpectUsageError(Operator(With(base_, {"--bogus", "1"})), "--bogus: unknown option");
  ExpectUsageError(Operator(With(base_, {"--lift", "1", "--script", "x.json"})), "--script: give either");
  ExpectUsageError(Operator(With(base_, {"--log", (dir_ / "no" / "such" / "log.jsonl").string()})),
                   "cannot open the log for writing");
}

TEST_F(LinkCli, OperatorBadScriptFilesNameTheField) {
  ExpectUsageError(Operator(With(base_, {"--script", (dir_ / "missing.json").string()})), "missing.json: cannot open");
  const std::string range = Write("range.json", R"([{"duration_s": 1}, {"duration_s": 1, "swing": -1200}])");
  ExpectUsageError(Operator(With(base_, {"--script", range})), "range.json: phases[1].swing: out of range");
  const std::string key = Write("key.json", R"([{"duration_s": 1, "acknowlege": true}])");
  ExpectUsageError(Operator(With(base_, {"--script", key})), "phases[0].acknowlege: unknown key");
  const std::string syntax = Write("syntax.json", "[\n  {\"duration_s\": 1\n]");
  ExpectUsageError(Operator(With(base_, {"--script", syntax})), "syntax.json: line 3");
}

TEST_F(LinkCli, OperatorWithNoControllerOnTcpExitsOne) {
  const std::string port = std::to_string(ClosedTcpPort());
  const Outcome o = Operator({"--tcp", "127.0.0.1:" + port, "--destination-id", "1", "--duration-s", "0.1"});
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("cannot connect to 127.0.0.1:" + port), std::string::npos) << o.output;
}

TEST_F(LinkCli, ProxyBadCommandLines) {
  const Args ok{"--listen", "127.0.0.1:0", "--to-udp", "127.0.0.1:9", "--duration-s", "0.1"};
  ExpectUsageError(Proxy({"--to-udp", "127.0.0.1:9"}), "--listen: required option missing");
  ExpectUsageError(Proxy({"--listen", "127.0.0.1:0"}), "give exactly one of --to-udp");
  ExpectUsageError(Proxy(With(ok, {"--to-tcp", "127.0.0.1:9"})), "give exactly one of --to-udp");
  ExpectUsageError(Proxy({"--listen", "nowhere:1", "--to-udp", "127.0.0.1:9"}), "--listen: expected HOST:PORT");
  ExpectUsageError(Proxy(With(ok, {"--corrupt", "1.5"})), "--corrupt: expected a number in [0");
  ExpectUsageError(Proxy(With(ok, {"--masquerade", "-0.1"})), "--masquerade: expected a number in [0");
  ExpectUsageError(Proxy(With(ok, {"--drop", "nan"})), "--drop: expected a number");
  ExpectUsageError(Proxy(With(ok, {"--seed", "abc"})), "--seed: expected a decimal integer");
  ExpectUsageError(Proxy(With(ok, {"--seed", "18446744073709551616"})), "--seed: expected a decimal integer");
  ExpectUsageError(Proxy(With(ok, {"--delay-ms", "50"})), "--delay-ms: only with --delay");
  ExpectUsageError(Proxy(With(ok, {"--delay", "0.1", "--delay-ms", "0"})), "--delay-ms: expected a number in [1");
  ExpectUsageError(Proxy(With(ok, {"--duration-s", "0"})), "--duration-s: expected a number");
  ExpectUsageError(Proxy(With(ok, {"stray"})), "stray: unexpected argument");
  ExpectUsageError(Proxy({"--listen", "127.0.0.1:47005", "--to-udp", "127.0.0.1:47005"}),
                   "--to-udp: is the --listen address");
  ExpectUsageError(Proxy(With(ok, {"--report", (dir_ / "no" / "such" / "r.json").string()})), "r.json");
}

TEST_F(LinkCli, ProxyWithNoControllerOnTcpExitsOne) {
  const std::string port = std::to_string(ClosedTcpPort());
  const Outcome o = Proxy({"--listen", "127.0.0.1:0", "--to-tcp", "127.0.0.1:" + port, "--duration-s", "0.1"});
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("cannot connect to 127.0.0.1:" + port), std::string::npos) << o.output;
}

}  // namespace
