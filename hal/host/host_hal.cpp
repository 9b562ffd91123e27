// hal:: functions for the host: the simulated machine stands in for the
// excavator; time is virtual (one period per cycle, no sleeping), so runs are
// as fast as the CPU allows and exactly repeatable.
#include <cstring>
#include <memory>

#include "core/tables/tables_view.hpp"
#include "hal/common/zone_lines.hpp"
#include "hal/hal.hpp"
#include "hal/host/host_backend.hpp"
#include "hal/host/real_time_pacer.hpp"

namespace hal {
namespace {

constexpr std::uint32_t kLampNeverSet = 0xFFFFFFFFu;

struct HostState {
  host::HostRun* run = nullptr;
  SimulatedMachine machine;
  std::unique_ptr<std::uint32_t[]> aligned_image;  // the parser wants 4-byte alignment
  std::size_t image_bytes = 0;
  core::ControllerConfig config{};
  core::KSource k_source = core::KSource::kDefault;
  core::TelemetryRecord last{};
  std::uint32_t lamp_bits = kLampNeverSet;  // the warning output as last set
  host::RealTimePacer pacer;
  const char* configure_error = nullptr;  // a refusal of the run, not of the script's bytes
};

constexpr const char* kLiveWithoutTransport =
    "run script operator source (byte 76) is 1, live frames, but this run has no operator transport: "
    "run it live (stickslip-sim run --live) or compile the scenario without \"link\": {\"source\": \"live\"}";

HostState& State() {
  static HostState state;
  return state;
}

// `result`, unless the run injects a failure of this call in this cycle.
core::Status Injected(host::InjectedFailure host::HostRun::*failure, core::Status result) {
  const HostState& s = State();
  if (s.run == nullptr || !(s.run->*failure).At(s.machine.cycle())) return result;
  return (s.run->*failure).status;
}

}  // namespace

namespace host {

core::Status Configure(HostRun& run) {
  HostState& s = State();
  s = HostState{};
  s.run = &run;
  s.image_bytes = run.table_image.size();
  s.aligned_image.reset(new std::uint32_t[(s.image_bytes + 3) / 4 + 1]());
  if (s.image_bytes > 0) std::memcpy(s.aligned_image.get(), run.table_image.data(), s.image_bytes);
  // The plant needs the machine's rate limits. An image that fails here also
  // fails in the controller, which then holds the machine in the safe state.
  core::TablesView view{};
  core::ImageFault fault{};
  core::ExcavatorParams params{};
  const bool image_ok = core::ParseTablesImage(reinterpret_cast<const std::uint8_t*>(s.aligned_image.get()),
                                               s.image_bytes, core::kAnyMachine, view, fault) == core::Status::kOk;
  if (image_ok && view.has_kinematics) params = view.kinematics;
  // The script's operator addresses the machine the image is for, as a
  // station configured for that machine would.
  const std::uint32_t addressed = image_ok ? view.info.machine_id : run.expected_machine_id;
  const core::Status loaded = s.machine.Init(run.run_script.data(), run.run_script.size(), params, addressed);
  if (loaded != core::Status::kOk) return loaded;
  // A live script has no operator of its own: without a transport no frame
  // would ever come, and the run would only show a link that never rose.
  if (s.machine.script().settings().link.source == RunOperatorSource::kLive && run.operator_transport == nullptr) {
    s.configure_error = kLiveWithoutTransport;
    return core::Status::kFailedPrecondition;
  }
  return core::Status::kOk;
}

const char* ConfigureError() {
  const HostState& s = State();
  return s.configure_error != nullptr ? s.configure_error : s.machine.script().error();
}

const SimulatedMachine& Machine() { return State().machine; }
const core::ControllerConfig& EffectiveConfig() { return State().config; }
core::KSource EffectiveKSource() { return State().k_source; }

}  // namespace host

core::Status Init() {
  const HostState& s = State();
  return s.run == nullptr ? core::Status::kFailedPrecondition : s.run->init_status;
}

const std::uint8_t* TableImage(std::size_t& size_bytes) {
  size_bytes = State().image_bytes;
  return reinterpret_cast<const std::uint8_t*>(State().aligned_image.get());
}

std::uint32_t ExpectedMachineId() {
  const HostState& s = State();
  if (s.run != nullptr && s.run->expected_machine_id != 0) return s.run->expected_machine_id;
  return s.machine.script().settings().machine_id;
}

void AdjustControllerConfig(core::ControllerConfig& config) {
  HostState& s = State();
  const RunSettings& rs = s.machine.script().settings();
  ApplyRunSettings(rs, config);
  if (s.run != nullptr && s.run->k_override_um > 0) config.k_um = s.run->k_override_um;
  // What the firmware loop will run with: it resolves k from this request
  // and the image it accepts, by the same rule (core::ApplyClearanceK).
  s.config = config;
  core::TablesView view{};
  core::ImageFault fault{};
  const bool image_ok = core::ParseTablesImage(reinterpret_cast<const std::uint8_t*>(s.aligned_image.get()),
                                               s.image_bytes, ExpectedMachineId(), view, fault) == core::Status::kOk;
  s.k_source = core::ApplyClearanceK(s.config, config.k_um, image_ok ? view.info.suggested_k_um : 0);
}

core::Status ReadJoints(core::JointAngles& out) {
  HostState& s = State();
  const core::Status read = s.machine.ReadJoints(out);
  return Injected(&host::HostRun::fail_read_joints, read);
}

void AdjustLinkConfig(core::link::LinkConfig& config) {
  ApplyRunLinkSettings(State().machine.script().settings(), config);
}

core::Status ReceiveOperatorFrame(std::uint8_t (&buffer)[core::link::kReceiveBufferBytes], std::size_t& size) {
  HostState& s = State();
  host::OperatorTransport* transport = s.run != nullptr ? s.run->operator_transport : nullptr;
  const core::Status got = transport != nullptr
                               ? transport->Receive(s.machine.cycle(), s.machine.time_us(), buffer, size)
                               : s.machine.ReceiveOperatorFrame(buffer, size);
  // An injected failure stands for one failed receive call, then the cycle's reads end.
  if (got == core::Status::kUnavailable) return got;
  return Injected(&host::HostRun::fail_receive_operator, got);
}

core::Status SendReturnFrame(const std::uint8_t (&frame)[core::link::kReturnFrameBytes]) {
  HostState& s = State();
  if (s.run == nullptr) return core::Status::kOk;
  if (s.run->on_return_frame) s.run->on_return_frame(s.machine.cycle(), frame);
  return s.run->operator_transport != nullptr ? s.run->operator_transport->Send(s.machine.cycle(), frame)
                                              : core::Status::kOk;
}

void StepCostBegin() {}
void StepCostEnd() {}

core::Status WriteSetpoints(const core::JointAngles& setpoints) {
  const core::Status written = Injected(&host::HostRun::fail_write_setpoints, core::Status::kOk);
  if (written == core::Status::kOk) State().machine.WriteSetpoints(setpoints);
  return written;
}

void CommandSafeState() { State().machine.CommandSafeState(); }
std::uint64_t WaitForNextCycle() {
  HostState& s = State();
  if (s.run == nullptr || !s.run->real_time) return s.machine.AdvanceCycle();
  return s.pacer.WaitForNextCycle(s.machine);
}
void KickWatchdog() {}

core::Status SendTelemetry(const core::TelemetryRecord& record) {
  HostState& s = State();
  const core::Status sent = Injected(&host::HostRun::fail_send_telemetry, core::Status::kOk);
  if (sent != core::Status::kOk) return sent;
  s.last = record;
  if (s.run != nullptr && s.run->on_cycle) s.run->on_cycle(record, s.machine.plant().actual());
  return sent;
}

// The record of the output, as a board reads its LEDs back: a line on every change.
void SetWarningOutput(core::Zone zone) {
  HostState& s = State();
  const std::uint32_t bits = WarningLampBits(zone);
  if (bits == s.lamp_bits) return;
  s.lamp_bits = bits;
  if (s.run != nullptr && s.run->on_zone_line) s.run->on_zone_line(WarningOutputLine(zone, bits).c_str());
}

core::Status SendIncursion(const core::IncursionEntry& entry, std::uint32_t overflow) {
  HostState& s = State();
  const core::Status sent = Injected(&host::HostRun::fail_send_incursion, core::Status::kOk);
  if (sent != core::Status::kOk) return sent;
  if (s.run != nullptr && s.run->on_zone_line) s.run->on_zone_line(IncursionLine(entry, overflow).c_str());
  return sent;
}

void Log(const char* text) {
  HostState& s = State();
  if (s.run != nullptr && s.run->on_log) s.run->on_log(text);
}

bool KeepRunning() {
  const HostState& s = State();
  if (s.run != nullptr && s.run->stop_requested != nullptr && *s.run->stop_requested != 0) return false;
  return s.machine.KeepRunning();
}

}  // namespace hal
