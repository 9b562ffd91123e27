#include "tools/link/operator_script.hpp"

#include "core/link/link_frame.hpp"
#include "tools/common/json_reader.hpp"

namespace tools::link {
namespace {

std::int16_t AxisOr(const JsonReader& phase, const char* key) {
  constexpr std::int64_t kLimit = core::link::kAxisLimitPerMille;
  return static_cast<std::int16_t>(phase.IntegerOr(key, 0, -kLimit, kLimit));
}

OperatorScript ReadPhases(const nlohmann::json& doc, const std::string& file) {
  const JsonReader top(doc, file, "");
  const bool bare_array = doc.is_array();
  if (!bare_array && !doc.is_object()) {
    top.Fail("expected an array of phases or an object {\"phases\": [...]}, found " + DescribeJson(doc));
  }
  if (!bare_array) top.RequireKeys({"phases"});
  const JsonReader phases = bare_array ? JsonReader(doc, file, "phases") : top.Array("phases");
  if (phases.Size() == 0) phases.Fail("expected at least one phase, found none");
  if (phases.Size() > kMaxPhases) {
    phases.Fail("expected at most " + std::to_string(kMaxPhases) + " phases, found " + std::to_string(phases.Size()));
  }
  OperatorScript script;
  for (std::size_t i = 0; i < phases.Size(); ++i) {
    const JsonReader ph = phases.At(i);
    ph.RequireKeys({"duration_s", "reach", "swing", "lift", "curl", "acknowledge"});
    ScriptPhase p;
    p.duration_s = ph.Number("duration_s", 0.001, kMaxPhaseSeconds);
    p.command.reach = AxisOr(ph, "reach");
    p.command.swing = AxisOr(ph, "swing");
    p.command.lift = AxisOr(ph, "lift");
    p.command.curl = AxisOr(ph, "curl");
    p.command.acknowledge = ph.BoolOr("acknowledge", false);
    script.phases.push_back(p);
  }
  return script;
}

}  // namespace

double OperatorScript::DurationS() const {
  double total = 0;
  for (const ScriptPhase& p : phases) total += p.duration_s;
  return total;
}

core::OperatorCommand OperatorScript::CommandAt(double elapsed_s) const {
  double end_s = 0;
  for (const ScriptPhase& p : phases) {
    end_s += p.duration_s;
    if (elapsed_s < end_s) return p.command;
  }
  return core::OperatorCommand{};
}

OperatorScript LoadOperatorScript(const std::string& path) { return ReadPhases(JsonReader::ParseFile(path), path); }

OperatorScript ParseOperatorScript(const std::string& text, const std::string& file_for_errors) {
  return ReadPhases(JsonReader::ParseText(text, file_for_errors), file_for_errors);
}

}  // namespace tools::link
