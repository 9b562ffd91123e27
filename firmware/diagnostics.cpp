#include "firmware/diagnostics.hpp"

#include "hal/common/text_line.hpp"
#include "hal/hal.hpp"

namespace firmware {

void StartRomTest(core::ImageScrubState& scrub, const std::uint8_t* image, const core::TablesInfo& info) {
  core::StartImageScrub(scrub, image, info.image_bytes, info.crc32);
  if (scrub.status == core::ImageScrubStatus::kIdle) return;
  hal::Log(hal::TextLine()
               .Text("rom test: ")
               .Dec(info.image_bytes)
               .Text(" bytes in slices of ")
               .Dec(core::kImageScrubSliceBytes)
               .Text(", a pass every ")
               .Dec(core::ImageScrubCyclesPerPass(info.image_bytes))
               .Text(" cycles; a flipped bit is reported within ")
               .Dec(core::ImageScrubDetectionBoundCycles(info.image_bytes))
               .Text(" cycles")
               .c_str());
}

void RunRomTestSlice(core::ImageScrubState& scrub, core::ControllerState& state) {
  if (scrub.status == core::ImageScrubStatus::kCorrupted) return;  // latched and reported already
  if (core::ScrubImageSlice(scrub) != core::ImageScrubStatus::kCorrupted) return;
  core::LatchFault(state, core::FaultCode::kTablesInvalid);
  // Over any fault latched before, which an acknowledgement could clear:
  // this one never is.
  state.latched_fault = core::FaultCode::kTablesInvalid;
  hal::Log(hal::TextLine()
               .Text("TABLES CORRUPTED at run time: rom test CRC ")
               .Hex32(scrub.found_crc)
               .Text(", header field ")
               .Hex32(scrub.found_field)
               .Text(", validated at boot ")
               .Hex32(scrub.boot_crc)
               .Text(" (cycle ")
               .Dec(state.cycle)
               .Text(", after ")
               .Dec(scrub.passes)
               .Text(" good passes)")
               .c_str());
  hal::Log("motion disabled: safe state latched until valid tables are flashed");
}

void HoldAfterFlowError(const ProgramFlow& flow, core::ControllerState& state) {
  if (flow.failed()) core::LatchFault(state, core::FaultCode::kProgramFlow);
}

void EndCycleAndKickWatchdog(ProgramFlow& flow, core::ControllerState& state) {
  const bool failed_before = flow.failed();
  const FlowVerdict verdict = flow.EndCycle();
  if (verdict.in_order && !failed_before) {
    hal::KickWatchdog();
    return;
  }
  if (failed_before) return;  // reported already; the watchdog is left to expire
  core::LatchFault(state, core::FaultCode::kProgramFlow);
  hal::CommandSafeState();
  hal::Log(hal::TextLine()
               .Text("FAULT program_flow: cycle ")
               .Dec(state.cycle - 1)
               .Text(" passed ")
               .Dec(verdict.checkpoints)
               .Text(" of ")
               .Dec(kCheckpointCount)
               .Text(" checkpoints, signature ")
               .Hex32(verdict.signature)
               .Text(" expected ")
               .Hex32(kExpectedFlowSignature)
               .Text("; watchdog no longer kicked")
               .c_str());
}

}  // namespace firmware
