// What stickslip-operator sends: a script of phases, each a command held for
// a duration, read from JSON (docs/link-tools.md):
//   [{"duration_s": 1.0, "reach": 0, "swing": 0, "lift": -500, "curl": 0, "acknowledge": false}, ...]
// or {"phases": [...]}. Axes are per mille in [-1000, 1000] (the frame's own
// range), missing axes are 0. Bad input is a ToolError naming the file and
// the field ("phases[2].lift").
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/cycle/cycle_types.hpp"

namespace tools::link {

inline constexpr double kMaxPhaseSeconds = 86400.0;
inline constexpr std::size_t kMaxPhases = 10000;

struct ScriptPhase {
  double duration_s = 0;
  core::OperatorCommand command{};
};

struct OperatorScript {
  std::vector<ScriptPhase> phases;

  double DurationS() const;
  // The command at elapsed_s from the start; after the last phase, neutral
  // (no motion, no acknowledge): a script that ends stops the machine.
  core::OperatorCommand CommandAt(double elapsed_s) const;
};

OperatorScript LoadOperatorScript(const std::string& path);
OperatorScript ParseOperatorScript(const std::string& text, const std::string& file_for_errors);

}  // namespace tools::link
