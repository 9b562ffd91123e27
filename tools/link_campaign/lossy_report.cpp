// The lossy digs' report: per stencil and loss rate, the safety claims, the
// link's counters and reactions, and how the operator's work degrades.
#include <algorithm>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tools/link_campaign/lossy_digs.hpp"

namespace tools::link_campaign {
namespace {

struct Group {
  std::size_t n = 0, safe = 0, finished = 0;
  double beyond_max_m3 = 0, sticky_min_m = 1e9, k_m = 0;
  double sent = 0, lost = 0, safe_s = 0, held = 0, target = 0, finish_s = 0, script_s = 0;
  double commanded = 0, achieved = 0;
  std::uint64_t boot = 0, timeouts = 0, degraded = 0, other = 0, recoveries = 0;
  std::uint64_t loss_counter = 0, wrong_order = 0;
  void Add(const LossyDig& d) {
    ++n;
    safe += d.tables_valid && d.safety_passed ? 1 : 0;
    beyond_max_m3 = std::max(beyond_max_m3, d.beyond_stencil_m3);
    sticky_min_m = std::min(sticky_min_m, d.sticky_min_true_m);
    k_m = d.k_m;
    sent += d.station.frames_sent;
    lost += d.station.frames_lost;
    safe_s += d.safe_state_cycles * d.period_s;
    held += d.held_fraction;
    target += d.target_fraction;
    if (d.finish_s >= 0) {
      ++finished;
      finish_s += d.finish_s;
    }
    script_s = d.script_s;
    commanded += d.commanded_speed_m_per_s;
    achieved += d.achieved_speed_m_per_s;
    boot += d.boot_trips;
    timeouts += d.timeout_trips;
    degraded += d.degraded_trips;
    other += d.other_trips;
    recoveries += d.station.recoveries;
    loss_counter += d.counters.loss;
    wrong_order += d.counters.wrong_order;
  }
};

std::string F(double v, int digits) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

std::string LossyMarkdown(const LossyCampaign& c, const std::vector<LossyDig>& digs) {
  std::vector<std::pair<std::string, double>> keys;
  for (const LossyDig& d : digs) {
    if (std::find(keys.begin(), keys.end(), std::make_pair(d.stencil, d.rate)) == keys.end()) {
      keys.emplace_back(d.stencil, d.rate);
    }
  }
  std::ostringstream o;
  o << "# The reference digs over a lossy link\n\n";
  o << digs.size() << " digs: " << c.seeds << " station seeds (from " << c.seed << ") per stencil and loss rate; the "
    << "station every " << c.send_interval_s * 1e3 << " ms on a seeded phase, latency " << c.latency_s * 1e3
    << " ms + up to " << c.jitter_s * 1e3 << " ms jitter, each frame lost (both ways) with the given probability; "
    << "on a link fault the operator sends " << c.ack_frames << " frames of neutral + acknowledge, then resumes the "
    << "script where it paused.\n\n";
  o << "**Safety: " << (AllSafe(digs) ? "every dig passed" : "SOME DIG FAILED")
    << "** (nothing dug beyond the stencil, teeth never inside it, sticky links >= k on exact geometry).\n\n";
  o << "| stencil | loss | digs | safe | dug beyond max (L) | closest sticky (m) / k | frames lost | boot "
       "trips | link timeouts | degraded | other trips | time in safe state (s/dig) | held command (% cycles) | target "
       "removed | finish (s) / script | commanded / achieved speed (m/s) |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [stencil, rate] : keys) {
    Group g;
    for (const LossyDig& d : digs) {
      if (d.stencil == stencil && d.rate == rate) g.Add(d);
    }
    const double n = static_cast<double>(g.n);
    o << "| " << stencil << " | " << F(rate * 100, 0) << " % | " << g.n << " | " << g.safe << " | "
      << F(g.beyond_max_m3 * 1e3, 2) << " | " << F(g.sticky_min_m, 3) << " / " << F(g.k_m, 2) << " | "
      << F(g.sent > 0 ? 100 * g.lost / g.sent : 0, 2) << " % | " << g.boot << " | " << g.timeouts << " | " << g.degraded
      << " | " << g.other << " | " << F(g.safe_s / n, 2) << " | " << F(100 * g.held / n, 1) << " | "
      << F(100 * g.target / n, 1) << " % | "
      << (g.finished == g.n ? F(g.finish_s / static_cast<double>(g.finished), 2) : std::string("not all finished"))
      << " / " << F(g.script_s, 1) << " | " << F(g.commanded / n, 3) << " / " << F(g.achieved / n, 3) << " |\n";
  }
  o << "\nframes lost: the station's random drops of its command frames; boot trips: the safe state at the "
       "first cycle because the frame on its way when the machine started was lost (no good frame yet counts as "
       "timed out), acknowledged by the operator; link timeouts, degraded, other trips: entries into the safe "
       "state after that, by their fault; held command: cycles of the script in which no new good frame "
       "arrived, so the controller acted on the last one (a 50 Hz station under a 100 Hz cycle: 50 % at no loss); "
       "finish: when the station sent the script's last command (later than the script's length by the "
       "recoveries' pauses); speeds: the mean commanded bucket translation and the true teeth speed, over the "
       "cycles with a command.\n";
  return o.str();
}

std::string LossyJson(const LossyCampaign& c, const std::vector<LossyDig>& digs) {
  nlohmann::json j;
  j["campaign"] = {{"rates", c.rates},           {"seeds", c.seeds},       {"seed", c.seed},
                   {"latency_s", c.latency_s},   {"jitter_s", c.jitter_s}, {"send_interval_s", c.send_interval_s},
                   {"ack_frames", c.ack_frames}, {"tail_s", c.tail_s}};
  j["all_safe"] = AllSafe(digs);
  for (const LossyDig& d : digs) {
    const core::link::LinkCounters& k = d.counters;
    j["digs"].push_back({{"stencil", d.stencil},
                         {"loss_rate", d.rate},
                         {"station_seed", d.station_seed},
                         {"tables_valid", d.tables_valid},
                         {"safety_passed", d.safety_passed},
                         {"k_m", d.k_m},
                         {"beyond_stencil_m3", d.beyond_stencil_m3},
                         {"beyond_tolerance_m3", d.beyond_tolerance_m3},
                         {"teeth_penetration_m", d.teeth_penetration_m},
                         {"sticky_min_true_m", d.sticky_min_true_m},
                         {"target_fraction", d.target_fraction},
                         {"script_s", d.script_s},
                         {"finish_s", d.finish_s},
                         {"cycles", d.cycles},
                         {"safe_state_cycles", d.safe_state_cycles},
                         {"boot_trips", d.boot_trips},
                         {"timeout_trips", d.timeout_trips},
                         {"degraded_trips", d.degraded_trips},
                         {"other_trips", d.other_trips},
                         {"held_fraction", d.held_fraction},
                         {"commanded_speed_m_per_s", d.commanded_speed_m_per_s},
                         {"achieved_speed_m_per_s", d.achieved_speed_m_per_s},
                         {"frames_sent", d.station.frames_sent},
                         {"frames_lost", d.station.frames_lost},
                         {"returns_lost", d.station.returns_lost},
                         {"recoveries", d.station.recoveries},
                         {"counters",
                          {{"good", k.good},
                           {"corruption", k.corruption},
                           {"repetition", k.repetition},
                           {"loss", k.loss},
                           {"wrong_order", k.wrong_order},
                           {"insertion", k.insertion},
                           {"delay", k.delay},
                           {"masquerade", k.masquerade},
                           {"addressing", k.addressing}}}});
  }
  return j.dump(1) + "\n";
}

}  // namespace tools::link_campaign
