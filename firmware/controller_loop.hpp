// The firmware's main loop (design: "functional core, imperative shell"):
// validate the tables, then each period read the HAL, step the core, write
// the HAL, kick the watchdog, send telemetry. The same function runs on the
// boards and in the host simulator.
#pragma once

namespace firmware {

// Returns 0 when hal::KeepRunning() ends the run normally, non-zero when the
// run ended with motion disabled by a latched fault (a test's exit code).
int RunController();

}  // namespace firmware
