#include "tools/station/view_sample.hpp"

#include <cmath>

#include "core/cycle/warning_zones.hpp"
#include "core/clearance/self_clearance.hpp"

namespace tools::station {
namespace {

constexpr double kDegPerBinary = 360.0 / 4294967296.0;

double Round3(double v) { return std::round(v * 1e3) / 1e3; }

}  // namespace

std::string SelfPairName(std::uint8_t index) {
  static const char* const kNames[core::kMaxLinks] = {"tracks", "house",  "boom",   "stick",
                                                      "bucket", "link 5", "link 6", "link 7"};
  if (index >= core::kMaxLinkPairs) return "";
  const core::LinkPair pair = core::LinkPairAt(index);
  return std::string(kNames[pair.b]) + "/" + kNames[pair.a];
}

ViewSample FromTelemetry(const Telemetry& t, std::size_t link_count) {
  const core::TelemetryRecord& r = t.record;
  ViewSample s;
  s.cycle = r.cycle;
  s.time_s = static_cast<double>(r.time_us) * 1e-6;
  s.measured = r.measured;
  s.command = {r.command.reach, r.command.swing, r.command.lift, r.command.curl};
  s.acknowledge = r.command.acknowledge;
  for (std::size_t l = 0; l < link_count && l < core::kMaxLinks; ++l) {
    s.clearance_mm.push_back(r.link_clearance_um[l] * 1e-3);
    s.zones.emplace_back(core::ZoneName(core::LinkZone(r.link_zones, static_cast<std::uint32_t>(l))));
  }
  s.clearance_min_mm = r.manipulator_clearance_um * 1e-3;
  s.outcome = OutcomeName(t.outcome);
  s.lambda = {r.lambda.x, r.lambda.y, r.lambda.z};
  s.status = StatusName(t.status);
  s.fault = FaultName(t.fault);
  s.link_state = LinkStateText(t.link_state);
  if (r.link.last_good_age_us != 0xFFFFFFFFu) s.link_age_ms = r.link.last_good_age_us * 1e-3;
  const core::link::LinkCounters& c = r.link.counters;
  s.counters = {c.good,      c.corruption, c.repetition, c.loss,      c.wrong_order,
                c.insertion, c.delay,      c.masquerade, c.addressing};
  s.self_pair = SelfPairName(r.self_pair);
  if (!s.self_pair.empty()) s.self_clearance_mm = r.self_clearance_um * 1e-3;
  return s;
}

bool IsContact(const ViewSample& s) { return s.outcome != "free"; }
bool IsFault(const ViewSample& s) { return s.fault != "none"; }

nlohmann::json SampleJson(const ViewSample& s, const MachineView& machine) {
  nlohmann::json j = machine.PoseJson(s.measured);
  j["t"] = Round3(s.time_s);
  j["cycle"] = s.cycle;
  nlohmann::json q = nlohmann::json::array();
  for (const auto& a : s.measured.q) q.push_back(Round3(a.raw * kDegPerBinary));
  j["q"] = q;
  j["cmd"] = s.command;
  j["ack"] = s.acknowledge;
  nlohmann::json cl = nlohmann::json::array();
  for (const double c : s.clearance_mm) cl.push_back(Round3(c));
  j["cl"] = cl;
  j["cmin"] = Round3(s.clearance_min_mm);
  j["mode"] = s.outcome;
  j["lam"] = {s.lambda[0] ? 1 : 0, s.lambda[1] ? 1 : 0, s.lambda[2] ? 1 : 0};
  j["status"] = s.status;
  j["fault"] = s.fault;
  j["ls"] = s.link_state;
  j["age"] = s.link_age_ms ? nlohmann::json(Round3(*s.link_age_ms)) : nlohmann::json(nullptr);
  j["ctr"] = s.counters;
  j["zones"] = s.zones;
  j["self"] = s.self_clearance_mm ? nlohmann::json{{"mm", Round3(*s.self_clearance_mm)}, {"pair", s.self_pair}}
                                  : nlohmann::json(nullptr);
  return j;
}

}  // namespace tools::station
