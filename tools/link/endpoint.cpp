#include "tools/link/endpoint.hpp"

#include <cstdio>

#include "tools/common/tool_error.hpp"

namespace tools::link {
namespace {

bool AllDigits(const std::string& s, bool hex) {
  if (s.empty()) return false;
  for (const char c : s) {
    const bool digit = c >= '0' && c <= '9';
    const bool hex_letter = (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
    if (!digit && !(hex && hex_letter)) return false;
  }
  return true;
}

// The digits are checked first, so the value only needs its range bounded.
std::uint64_t ParseBounded(const std::string& digits, int base, std::uint64_t max, bool& ok) {
  std::uint64_t v = 0;
  for (const char c : digits) {
    const int d = c <= '9' ? c - '0' : (c | 0x20) - 'a' + 10;
    v = v * static_cast<std::uint64_t>(base) + static_cast<std::uint64_t>(d);
    if (v > max) {
      ok = false;
      return 0;
    }
  }
  ok = true;
  return v;
}

}  // namespace

LinkAddress ParseLinkAddress(const std::string& text, const std::string& option, bool allow_any_port) {
  const std::string expected = std::string("expected HOST:PORT (an IPv4 address or localhost, a port in ") +
                               (allow_any_port ? "0..65535, 0 for any free port" : "1..65535") + "), found \"" + text +
                               "\"";
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0) throw ToolError("command line", option, expected);
  const std::string host = text.substr(0, colon);
  const std::string port_text = text.substr(colon + 1);
  bool ok = false;
  const std::uint64_t port =
      AllDigits(port_text, false) && port_text.size() <= 5 ? ParseBounded(port_text, 10, 65535, ok) : 0;
  if (!ok || (port == 0 && !allow_any_port)) throw ToolError("command line", option, expected);
  boost::system::error_code ec;
  const auto address = boost::asio::ip::make_address_v4(host == "localhost" ? "127.0.0.1" : host, ec);
  if (ec) throw ToolError("command line", option, expected);
  return {boost::asio::ip::address(address), static_cast<std::uint16_t>(port)};
}

std::string FormatLinkAddress(const boost::asio::ip::address& address, std::uint16_t port) {
  return address.to_string() + ":" + std::to_string(port);
}

std::uint32_t ParseLinkId(const std::string& text, const std::string& option) {
  const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
  const std::string digits = hex ? text.substr(2) : text;
  bool ok = false;
  const std::uint64_t v =
      AllDigits(digits, hex) && digits.size() <= 10 ? ParseBounded(digits, hex ? 16 : 10, 0xFFFFFFFFu, ok) : 0;
  if (!ok) {
    throw ToolError("command line", option,
                    "expected a 32-bit ID, hex with 0x (0x53544E31) or decimal (1398033969), found \"" + text + "\"");
  }
  return static_cast<std::uint32_t>(v);
}

std::string FormatLinkId(std::uint32_t id) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", static_cast<unsigned>(id));
  return buf;
}

}  // namespace tools::link
