// Command-line values of the link tools: HOST:PORT addresses and the 32-bit
// station and machine IDs. Every bad value is a ToolError naming the option.
#pragma once

#include <cstdint>
#include <string>

#include <boost/asio/ip/address.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ip/udp.hpp>

namespace tools::link {

struct LinkAddress {
  boost::asio::ip::address address;
  std::uint16_t port = 0;

  boost::asio::ip::udp::endpoint Udp() const { return {address, port}; }
  boost::asio::ip::tcp::endpoint Tcp() const { return {address, port}; }
};

// "HOST:PORT": HOST an IPv4 address or "localhost" (no name lookup: the link
// is configured, not discovered); PORT 1..65535, or 0 when allow_any_port
// (a listener the system gives a free port).
LinkAddress ParseLinkAddress(const std::string& text, const std::string& option, bool allow_any_port);

std::string FormatLinkAddress(const boost::asio::ip::address& address, std::uint16_t port);

// A 32-bit ID: hex with 0x (0x53544E31) or decimal. Bare hex is refused: "12345678"
// would be ambiguous, and a wrong machine ID only shows as addressing errors.
std::uint32_t ParseLinkId(const std::string& text, const std::string& option);

// "0x53544E31".
std::string FormatLinkId(std::uint32_t id);

}  // namespace tools::link
