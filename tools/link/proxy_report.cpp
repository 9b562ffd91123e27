#include "tools/link/proxy_report.hpp"

#include <nlohmann/json.hpp>

namespace tools::link {

std::string ProxyReportJson(const InjectorConfig& config, const InjectionCounts& c, const ProxyCounts& proxy,
                            const LinkStats& upstream, const LinkStats& downstream) {
  nlohmann::ordered_json j;
  j["seed"] = config.seed;
  const FaultRates& r = config.rates;
  j["rates"] = {{"drop", r.drop},
                {"corrupt", r.corrupt},
                {"masquerade", r.masquerade},
                {"misaddress", r.misaddress},
                {"duplicate", r.duplicate},
                {"reorder", r.reorder},
                {"delay", r.delay}};
  j["delay_ms"] = config.delay_ms;
  j["frames_in"] = c.frames_in;
  j["frames_out"] = c.frames_out;
  j["dropped"] = c.dropped;
  j["corrupted"] = c.corrupted;
  j["masqueraded"] = c.masqueraded;
  j["misaddressed"] = c.misaddressed;
  j["duplicated"] = c.duplicated;
  j["reordered"] = c.reordered;
  j["delayed"] = c.delayed;
  j["passed_invalid"] = c.passed_invalid;
  j["delay_queue_full"] = proxy.delay_queue_full;
  j["downstream_send_errors"] = downstream.send_errors;
  j["downstream_stream_dropped"] = downstream.stream_dropped;
  j["downstream_stream_oversize"] = downstream.stream_oversize;
  j["downstream_closed"] = downstream.stream_closed;
  j["return_frames_in"] = proxy.return_frames_in;
  j["return_frames_out"] = upstream.frames_sent;
  j["return_frames_without_sender"] = proxy.returns_without_sender;
  j["upstream_send_errors"] = upstream.send_errors - proxy.returns_without_sender;
  return j.dump(2);
}

}  // namespace tools::link
