// stickslip-link-proxy's command line, checked whole before any socket opens.
#pragma once

#include <optional>
#include <string>

#include "tools/link/endpoint.hpp"
#include "tools/link/fault_injector.hpp"

namespace tools::link {

extern const char* const kProxyUsage;

struct ProxyOptions {
  LinkAddress listen;   // UDP, from the sender; port 0: any free port (printed at start)
  bool to_tcp = false;  // COBS over TCP downstream, else UDP
  LinkAddress downstream;
  InjectorConfig injector;
  std::optional<double> duration_s;  // none: until SIGINT or SIGTERM
  std::string report_path;           // empty: stdout only
};

// Throws ToolError naming the option.
ProxyOptions ParseProxyOptions(int argc, char** argv);

}  // namespace tools::link
