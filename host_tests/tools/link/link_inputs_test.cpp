// The link tools' inputs: addresses, IDs and operator scripts, with the
// error each bad one gets (what, where, what was expected).
#include <gtest/gtest.h>

#include <string>

#include "tools/common/tool_error.hpp"
#include "tools/link/endpoint.hpp"
#include "tools/link/operator_script.hpp"

namespace {

using tools::link::ParseLinkAddress;
using tools::link::ParseLinkId;
using tools::link::ParseOperatorScript;

// The message of the ToolError `f` throws, or "" (a failure) if it throws none.
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const tools::ToolError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(LinkAddress, HostAndPort) {
  const auto a = ParseLinkAddress("127.0.0.1:47000", "--udp", false);
  EXPECT_EQ(a.address.to_string(), "127.0.0.1");
  EXPECT_EQ(a.port, 47000);
  EXPECT_EQ(ParseLinkAddress("localhost:1", "--udp", false).address.to_string(), "127.0.0.1");
  EXPECT_EQ(ParseLinkAddress("127.0.0.1:0", "--listen", true).port, 0);
  for (const char* bad : {"127.0.0.1", ":47000", "127.0.0.1:", "127.0.0.1:65536", "127.0.0.1:-1", "127.0.0.1:4x",
                          "host.example:47000", "300.0.0.1:1", "127.0.0.1:0"}) {
    const std::string e = ErrorOf([&] { ParseLinkAddress(bad, "--udp", false); });
    EXPECT_TRUE(Contains(e, "--udp: expected HOST:PORT")) << bad << ": " << e;
    EXPECT_TRUE(Contains(e, bad)) << e;
  }
}

TEST(LinkId, HexWithPrefixOrDecimal) {
  EXPECT_EQ(ParseLinkId("0x53544E31", "--source-id"), 0x53544E31u);
  EXPECT_EQ(ParseLinkId("0X1234abcd", "--source-id"), 0x1234ABCDu);
  EXPECT_EQ(ParseLinkId("1398033969", "--source-id"), 0x53544E31u);
  EXPECT_EQ(ParseLinkId("4294967295", "--source-id"), 0xFFFFFFFFu);
  EXPECT_EQ(tools::link::FormatLinkId(0x53544E31u), "0x53544E31");
  for (const char* bad : {"", "0x", "12ab", "4294967296", "0x100000000", "-1", "0x12 ", "1e3"}) {
    const std::string e = ErrorOf([&] { ParseLinkId(bad, "--destination-id"); });
    EXPECT_TRUE(Contains(e, "--destination-id: expected a 32-bit ID")) << bad << ": " << e;
  }
}

TEST(OperatorScript, PhasesInOrderThenNeutral) {
  const auto s = ParseOperatorScript(
      R"([{"duration_s": 1.0, "lift": -500}, {"duration_s": 0.5, "reach": 1000, "swing": -1000, "curl": 3,
          "acknowledge": true}])",
      "s.json");
  ASSERT_EQ(s.phases.size(), 2u);
  EXPECT_DOUBLE_EQ(s.DurationS(), 1.5);
  EXPECT_EQ(s.CommandAt(0.0), (core::OperatorCommand{0, 0, -500, 0, false}));
  EXPECT_EQ(s.CommandAt(0.999), (core::OperatorCommand{0, 0, -500, 0, false}));
  EXPECT_EQ(s.CommandAt(1.0), (core::OperatorCommand{1000, -1000, 0, 3, true}));
  EXPECT_EQ(s.CommandAt(1.5), (core::OperatorCommand{}));
  EXPECT_EQ(s.CommandAt(1e9), (core::OperatorCommand{}));
  const auto o = ParseOperatorScript(R"({"phases": [{"duration_s": 2, "curl": -1}]})", "o.json");
  EXPECT_EQ(o.CommandAt(1.0).curl, -1);
}

TEST(OperatorScript, BadFieldsAreNamed) {
  struct Case {
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {R"([{"duration_s": 1, "lift": 1001}])", "s.json: phases[0].lift: out of range"},
      {R"([{"duration_s": 1, "lift": -1001}])", "phases[0].lift: out of range"},
      {R"([{"duration_s": 1}, {"duration_s": 1, "swing": 2.5}])", "phases[1].swing: expected an integer"},
      {R"([{"duration_s": 1, "lfit": 0}])", "phases[0].lfit: unknown key"},
      {R"([{"lift": 0}])", "phases[0].duration_s"},
      {R"([{"duration_s": 0}])", "phases[0].duration_s: out of range"},
      {R"([{"duration_s": "long"}])", "phases[0].duration_s: expected a number"},
      {R"([{"duration_s": 1, "acknowledge": "yes"}])", "phases[0].acknowledge: expected true or false"},
      {R"([])", "phases: expected at least one phase"},
      {R"({"phases": 3})", "phases: expected an array"},
      {R"({"phasez": []})", "phasez: unknown key"},
      {R"(42)", "expected an array of phases"},
      {"[\n{\"duration_s\": 1,}\n]", "s.json: line 2"},
  };
  for (const Case& c : cases) {
    const std::string e = ErrorOf([&] { ParseOperatorScript(c.text, "s.json"); });
    EXPECT_TRUE(Contains(e, c.expected)) << c.text << " gave: " << e;
  }
}

}  // namespace
