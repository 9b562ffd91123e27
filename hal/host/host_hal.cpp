// hal:: functions for the host: the simulated machine stands in for the
// excavator; time is virtual (one period per cycle, no sleeping), so runs are
// as fast as the CPU allows and exactly repeatable.
#include <cstring>
#include <memory>

#include "core/tables/tables_view.hpp"
#include "hal/hal.hpp"
#include "hal/host/host_backend.hpp"

namespace hal {
namespace {

struct HostState {
  host::HostRun* run = nullptr;
  SimulatedMachine machine;
  std::unique_ptr<std::uint32_t[]> aligned_image;  // the parser wants 4-byte alignment
  std::size_t image_bytes = 0;
  core::ControllerConfig config{};
  core::KSource k_source = core::KSource::kDefault;
  core::TelemetryRecord last{};
};

HostState& State() {
  static HostState state;
  return state;
}

}  // namespace

namespace host {

std::string Configure(HostRun& run) {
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
  if (core::ParseTablesImage(reinterpret_cast<const std::uint8_t*>(s.aligned_image.get()), s.image_bytes,
                             core::kAnyMachine, view, fault) == core::Status::kOk &&
      view.has_kinematics) {
    params = view.kinematics;
  }
  const char* error = nullptr;
  if (!s.machine.Init(run.run_script.data(), run.run_script.size(), params, error)) return error;
  return "";
}

const SimulatedMachine& Machine() { return State().machine; }
const core::ControllerConfig& EffectiveConfig() { return State().config; }
core::KSource EffectiveKSource() { return State().k_source; }

}  // namespace host

core::Status Init() { return State().run == nullptr ? core::Status::kFailedPrecondition : core::Status::kOk; }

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

bool ReadJoints(core::JointAngles& out) { return State().machine.ReadJoints(out); }
bool ReadOperator(core::OperatorCommand& out) { return State().machine.ReadOperator(out); }
void WriteSetpoints(const core::JointAngles& setpoints) { State().machine.WriteSetpoints(setpoints); }
void CommandSafeState() { State().machine.CommandSafeState(); }
std::uint64_t WaitForNextCycle() { return State().machine.AdvanceCycle(); }
void KickWatchdog() {}

void SendTelemetry(const core::TelemetryRecord& record) {
  HostState& s = State();
  s.last = record;
  if (s.run != nullptr && s.run->on_cycle) s.run->on_cycle(record, s.machine.plant().actual());
}

void Log(const char* text) {
  HostState& s = State();
  if (s.run != nullptr && s.run->on_log) s.run->on_log(text);
}

bool KeepRunning() { return State().machine.KeepRunning(); }

}  // namespace hal
