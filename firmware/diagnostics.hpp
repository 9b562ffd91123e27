// The run-time diagnostics of the controller loop (docs/reliability.md,
// "Run-time diagnostics"), as the shell around their pure parts:
// - the periodic ROM test: core::ImageScrub over the validated table image,
//   one slice per cycle, its verdict latched into the controller and logged;
// - program-flow monitoring: firmware::ProgramFlow's verdict decides whether
//   the cycle may kick the watchdog.
// Host and boards run both alike, so their telemetry stays bit-identical.
#pragma once

#include <cstdint>

#include "core/cycle/controller.hpp"
#include "core/tables/image_scrub.hpp"
#include "core/tables/tables_view.hpp"
#include "firmware/program_flow.hpp"

namespace firmware {

// Arms the ROM test over the image that `info` was validated from, and says
// on the log how long a pass takes and within how many cycles a flip is seen.
void StartRomTest(core::ImageScrubState& scrub, const std::uint8_t* image, const core::TablesInfo& info);

// One slice. A mismatch latches kTablesInvalid over any other fault (the
// tables are no longer what was validated: never cleared by an
// acknowledgement, and the map is no longer read) and is reported once.
void RunRomTestSlice(core::ImageScrubState& scrub, core::ControllerState& state);

// Before the step: after a program-flow error the machine stays held, even
// if the operator acknowledges (the watchdog ends the run on a board).
void HoldAfterFlowError(const ProgramFlow& flow, core::ControllerState& state);

// Ends the cycle's flow record and kicks the watchdog only if every
// checkpoint passed once, in order. The first error latches kProgramFlow,
// commands the safe state and is reported; no kick ever follows it.
void EndCycleAndKickWatchdog(ProgramFlow& flow, core::ControllerState& state);

}  // namespace firmware
