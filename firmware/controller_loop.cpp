#include "firmware/controller_loop.hpp"

#include "core/cycle/controller.hpp"
#include "core/tables/image_scrub.hpp"
#include "core/tables/tables_view.hpp"
#include "firmware/cycle_output.hpp"
#include "firmware/diagnostics.hpp"
#include "firmware/operator_frames.hpp"
#include "firmware/program_flow.hpp"
#include "firmware/zone_output.hpp"
#include "hal/common/text_line.hpp"
#include "hal/hal.hpp"

namespace firmware {
namespace {

// Static: the cycle's working memory is fixed at link time, never on the
// heap and not on a small stack.
core::TablesView g_tables;
core::ControllerState g_state;
core::ImageScrubState g_rom_test;
ProgramFlow g_flow;
OutputFailures g_failures;
core::link::OperatorLink g_link;
ReceivedFrames g_frames;
core::IncursionLog g_incursions;
std::uint32_t g_machine_id;  // the destination of the operator's frames, the source of the return frames

void LogTables(const core::TablesView& t) {
  const auto& g = t.map.geometry();
  hal::Log(hal::TextLine()
               .Text("tables ok: machine ")
               .Text(t.info.machine_name)
               .Text(" id ")
               .Hex32(t.info.machine_id)
               .Text(" crc ")
               .Hex32(t.info.crc32)
               .c_str());
  hal::Log(hal::TextLine()
               .Text("map ")
               .Dec(g.nx)
               .Text("x")
               .Dec(g.ny)
               .Text("x")
               .Dec(g.nz)
               .Text(" voxels at ")
               .Dec(g.voxel_um)
               .Text(" um, step ")
               .Dec(g.code_step_um)
               .Text(" um; spheres ")
               .Dec(t.model.TotalSpheres())
               .c_str());
}

// Brings up the HAL, resolves the configuration and validates the tables.
// Whatever fails here leaves a fault latched that no acknowledgement clears.
core::ControllerConfig Boot() {
  const core::Status hal_up = hal::Init();
  if (hal_up != core::Status::kOk) hal::Log("hal init failed: motion disabled");
  core::ControllerConfig config = core::DefaultControllerConfig();
  config.k_um = core::kKNotRequested;  // the HAL may request one (the run script's k)
  hal::AdjustControllerConfig(config);
  const std::int32_t requested_k_um = config.k_um;

  std::size_t image_bytes = 0;
  const std::uint8_t* image = hal::TableImage(image_bytes);
  core::ImageFault fault = core::ImageFault::kNone;
  std::uint32_t fault_at = 0;
  const core::Status parsed =
      core::ParseTablesImage(image, image_bytes, hal::ExpectedMachineId(), g_tables, fault, fault_at);
  const core::KSource k_source =
      core::ApplyClearanceK(config, requested_k_um, parsed == core::Status::kOk ? g_tables.info.suggested_k_um : 0);
  if (parsed != core::Status::kOk) {
    hal::Log(hal::TextLine()
                 .Text("TABLES REJECTED: ")
                 .Text(core::ImageFaultName(fault))
                 .Text(" (byte ")
                 .Dec(fault_at)
                 .Text(")")
                 .c_str());
    hal::Log("motion disabled: safe state latched until valid tables are flashed");
    g_state = core::ControllerState{};
    core::LatchFault(g_state, core::FaultCode::kTablesInvalid);
  } else if (core::InitController(g_tables, config, g_state) != core::Status::kOk) {
    if (g_state.latched_fault == core::FaultCode::kConfigInvalid) {
      hal::Log(hal::TextLine()
                   .Text("CONFIG REJECTED: ")
                   .Text(core::ConfigFaultName(core::ValidateConfigForTables(config, g_tables)))
                   .Text("; motion disabled")
                   .c_str());
    } else {
      hal::Log("TABLES REJECTED: no excavator kinematics or wrong link count; motion disabled");
    }
  } else {
    LogTables(g_tables);
    StartRomTest(g_rom_test, image, g_tables.info);
    hal::Log(hal::TextLine()
                 .Text("clearance k ")
                 .Dec(config.k_um)
                 .Text(" um from the ")
                 .Text(core::KSourceName(k_source))
                 .c_str());
  }
  // A HAL not as configured (a rejected run script) runs no configuration
  // the controller can trust; the first fault latched above stays.
  if (hal_up != core::Status::kOk) core::LatchFault(g_state, core::FaultCode::kConfigInvalid);
  g_machine_id = parsed == core::Status::kOk ? g_tables.info.machine_id : hal::ExpectedMachineId();
  g_link.Configure(OperatorLinkConfig(g_machine_id));
  return config;
}

// One period: read the HAL, step the core, write the HAL, send telemetry,
// kick the watchdog, with the program-flow checkpoints in between.
void RunCycle(const core::ControllerConfig& config, std::uint64_t now_us, core::CycleOutput& out) {
  HoldAfterSetpointFailure(g_failures, g_state);
  core::CycleInput in{};
  in.time_us = now_us;
  in.measured_valid = hal::ReadJoints(in.measured) == core::Status::kOk;
  g_flow.Pass(Checkpoint::kJointsRead);
  CollectOperatorFrames(g_frames);
  hal::StepCostBegin();  // the boards' CST figure, the link's decoding included: from here to StepCostEnd
  AcceptOperatorFrames(g_frames, now_us, g_link, in);
  g_flow.Pass(Checkpoint::kOperatorRead);
  RunRomTestSlice(g_rom_test, g_state);
  g_flow.Pass(Checkpoint::kRomSliceChecked);
  HoldAfterFlowError(g_flow, g_state);
  core::Step(g_tables, config, g_state, in, out);
  core::RecordIncursions(g_incursions, out.telemetry);  // in the measured step: its cost is the cycle's
  g_flow.Pass(Checkpoint::kStepped);
  hal::StepCostEnd();
  WriteOutput(out, g_state, g_failures);
  g_flow.Pass(Checkpoint::kOutputWritten);
  SendTelemetryRecord(out.telemetry, g_failures);
  SendZoneOutputs(out.telemetry, g_incursions, g_failures);
  SendReturnFrame(out.telemetry, g_machine_id, g_failures.return_frames_lost);
  g_flow.Pass(Checkpoint::kTelemetrySent);
  EndCycleAndKickWatchdog(g_flow, g_state);  // only after every checkpoint, in order
}

}  // namespace

int RunController() {
  // A board boots once, but the host runs the loop again and again (sweeps,
  // tests): nothing of a previous run's image, flow or failures may carry over.
  g_rom_test = core::ImageScrubState{};
  g_flow = ProgramFlow{};
  g_failures = OutputFailures{};
  g_incursions = core::IncursionLog{};
  const core::ControllerConfig config = Boot();

  bool have_time = false;
  std::uint64_t last_time_us = 0;
  core::CycleOutput out{};
  while (hal::KeepRunning()) {  // a controller runs until power-off; a test's script ends it
    const std::uint64_t now_us = hal::WaitForNextCycle();
    g_flow.Pass(Checkpoint::kCycleStarted);
    // A late cycle means the last one overran: the filter's result may be stale.
    if (have_time && now_us - last_time_us > config.period_us + config.period_us / 2) {
      core::LatchFault(g_state, core::FaultCode::kCycleOverrun);
    }
    have_time = true;
    last_time_us = now_us;
    RunCycle(config, now_us, out);
  }
  FlushIncursionLog(g_incursions, g_failures);
  ReportTelemetryLoss(g_failures);
  return g_state.latched_fault == core::FaultCode::kNone ? 0 : 1;
}

}  // namespace firmware
