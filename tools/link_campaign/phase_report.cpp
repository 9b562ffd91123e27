// The loss-phases campaign's report: the distribution of the time to the
// safe state, its histogram in cycles, and every failing run.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tools/link_campaign/loss_phases.hpp"

namespace tools::link_campaign {
namespace {

// Nearest rank on the sorted values.
std::int64_t Percentile(std::vector<std::int64_t> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double rank = p / 100.0 * static_cast<double>(v.size());
  std::size_t i = rank <= 1 ? 0 : static_cast<std::size_t>(std::ceil(rank)) - 1;
  return v[std::min(i, v.size() - 1)];
}

std::string Ms(std::int64_t us) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", static_cast<double>(us) * 1e-3);
  return b;
}

template <typename F>
std::vector<std::int64_t> Column(const PhaseCampaignResult& r, F f) {
  std::vector<std::int64_t> v;
  for (const PhaseRun& run : r.runs) {
    if (run.trip_cycle >= 0) v.push_back(f(run));
  }
  return v;
}

void DistributionRow(std::ostringstream& o, const char* name, const std::vector<std::int64_t>& v) {
  o << "| " << name << " | " << v.size();
  for (const double p : {0.0, 50.0, 90.0, 99.0, 100.0}) o << " | " << Ms(Percentile(v, p));
  o << " |\n";
}

// Runs per whole number of cycles (the values in µs, floored to cycles).
std::map<std::int64_t, std::size_t> Histogram(const std::vector<std::int64_t>& v, std::uint32_t period_us) {
  std::map<std::int64_t, std::size_t> h;
  for (const std::int64_t x : v) ++h[x >= 0 ? x / period_us : -((-x + period_us - 1) / period_us)];
  return h;
}

void HistogramTable(std::ostringstream& o, const char* name, const std::vector<std::int64_t>& v,
                    std::uint32_t period_us) {
  o << "\n"
    << name << " (runs per cycle count, a cycle " << period_us / 1000 << " ms):\n\n| cycles | runs |\n|---|---|\n";
  for (const auto& [cycles, n] : Histogram(v, period_us)) o << "| " << cycles << " | " << n << " |\n";
}

}  // namespace

std::string PhaseMarkdown(const PhaseCampaignResult& r) {
  const PhaseCampaign& c = r.campaign;
  const auto receipt = Column(r, [](const PhaseRun& x) { return x.receipt_to_trip_us; });
  const auto arrival = Column(r, [](const PhaseRun& x) { return x.arrival_to_trip_us; });
  const auto outage = Column(r, [](const PhaseRun& x) { return x.outage_to_trip_us; });
  std::size_t held = 0;
  std::uint32_t held_min = UINT32_MAX, held_max = 0;
  for (const PhaseRun& x : r.runs) {
    if (!x.held) continue;
    ++held;
    held_min = std::min(held_min, x.held_cycles);
    held_max = std::max(held_max, x.held_cycles);
  }
  std::ostringstream o;
  o << "# Link loss at " << r.runs.size() << " random phases\n\n";
  o << "Scenario " << r.scenario << " cut to " << c.outage_to_s << " s + timeout + 0.5 s; campaign seed " << c.seed
    << "; link timeout " << r.timeout_us / 1000 << " ms, controller period " << r.period_us / 1000
    << " ms; station every " << c.send_interval_s * 1e3 << " ms on a random phase, latency " << c.latency_s * 1e3
    << " ms + jitter up to a bound drawn in [0, " << c.jitter_max_s * 1e3 << "] ms; total outage at a time drawn in ["
    << c.outage_from_s << ", " << c.outage_to_s << "] s.\n\n";
  const std::int64_t bound = std::int64_t{r.timeout_us} + r.period_us;
  o << "**" << (r.runs.size() - r.failures) << " of " << r.runs.size() << " runs** reached the safe state with "
    << "link_timeout within timeout + one period (" << Ms(bound) << " ms) of the last good frame's receipt and of its "
    << "arrival, and held from there on; " << r.failures << " failed.\n\n";
  o << "| time to safe state + link_timeout (ms) | runs | min | p50 | p90 | p99 | max "
       "|\n|---|---|---|---|---|---|---|\n";
  DistributionRow(o, "from the last good frame's receipt (its cycle)", receipt);
  DistributionRow(o, "from the last good frame's arrival", arrival);
  DistributionRow(o, "from the outage", outage);
  HistogramTable(o, "From the last good frame's receipt", receipt, r.period_us);
  HistogramTable(o, "From the outage", outage, r.period_us);
  o << "\nHeld: " << held << " of " << r.runs.size()
    << " runs stayed in safe state with link_timeout from the trip to the run's end (" << (held ? held_min : 0)
    << " to " << held_max << " cycles), every cycle with the setpoint equal to the measured joints and the plant "
    << "still: the setpoints stop changing from the trip on.\n";
  if (r.failures > 0) {
    o << "\nFailures:\n\n";
    for (const PhaseRun& x : r.runs) {
      if (!x.failure.empty())
        o << "- run " << x.index << " (station seed " << x.station_seed << "): " << x.failure << "\n";
    }
  }
  return o.str();
}

std::string PhaseJson(const PhaseCampaignResult& r) {
  nlohmann::json j;
  const PhaseCampaign& c = r.campaign;
  j["campaign"] = {{"runs", c.runs},
                   {"seed", c.seed},
                   {"outage_from_s", c.outage_from_s},
                   {"outage_to_s", c.outage_to_s},
                   {"latency_s", c.latency_s},
                   {"jitter_max_s", c.jitter_max_s},
                   {"send_interval_s", c.send_interval_s}};
  j["scenario"] = r.scenario;
  j["timeout_us"] = r.timeout_us;
  j["period_us"] = r.period_us;
  j["failures"] = r.failures;
  for (const auto& [name, f] : std::vector<std::pair<const char*, std::int64_t PhaseRun::*>>{
           {"receipt_to_trip_us", &PhaseRun::receipt_to_trip_us},
           {"arrival_to_trip_us", &PhaseRun::arrival_to_trip_us},
           {"outage_to_trip_us", &PhaseRun::outage_to_trip_us}}) {
    const auto v = Column(r, [f = f](const PhaseRun& x) { return x.*f; });
    j["distribution"][name] = {{"min", Percentile(v, 0)},
                               {"p50", Percentile(v, 50)},
                               {"p90", Percentile(v, 90)},
                               {"p99", Percentile(v, 99)},
                               {"max", Percentile(v, 100)}};
    for (const auto& [cycles, n] : Histogram(v, r.period_us)) j["histogram_cycles"][name][std::to_string(cycles)] = n;
  }
  for (const PhaseRun& x : r.runs) {
    j["runs"].push_back({{"index", x.index},
                         {"station_seed", x.station_seed},
                         {"phase_us", x.phase_us},
                         {"jitter_us", x.jitter_us},
                         {"outage_us", x.outage_us},
                         {"last_good_cycle", x.last_good_cycle},
                         {"last_sequence", x.last_sequence},
                         {"trip_cycle", x.trip_cycle},
                         {"receipt_to_trip_us", x.receipt_to_trip_us},
                         {"arrival_to_trip_us", x.arrival_to_trip_us},
                         {"outage_to_trip_us", x.outage_to_trip_us},
                         {"held_cycles", x.held_cycles},
                         {"held", x.held},
                         {"failure", x.failure}});
  }
  return j.dump(1) + "\n";
}

}  // namespace tools::link_campaign
