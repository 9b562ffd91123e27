// The host backend of the HAL: the simulated excavator (hal::SimulatedMachine)
// driven by a run script, the table image from memory (loaded from a file by
// the simulator), and hooks through which the simulator observes each cycle.
// Host-only: it may use the standard library.
#pragma once

#include <csignal>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/cycle/controller_config.hpp"
#include "core/cycle/cycle_types.hpp"
#include "core/link/link_frame.hpp"
#include "core/link/operator_link.hpp"
#include "core/status.hpp"
#include "hal/common/simulated_machine.hpp"

namespace hal::host {

// A test hook: one HAL call fails with `status` in the cycles
// [from_cycle, from_cycle + cycles) of the simulated machine (its cycle
// index, which is the telemetry's cycle). Never, by default.
struct InjectedFailure {
  static constexpr std::uint32_t kNever = 0xFFFFFFFFu;
  std::uint32_t from_cycle = kNever;
  std::uint32_t cycles = kNever;  // kNever: to the end of the run
  core::Status status = core::Status::kFailedPrecondition;

  bool At(std::uint32_t cycle) const { return cycle >= from_cycle && cycle - from_cycle < cycles; }
};

// Where the operator's frames come from when not from the run script's
// operator: a live UDP socket, a recorded schedule, a simulated station.
// Host-only. Called by hal::ReceiveOperatorFrame and hal::SendReturnFrame,
// with the simulated machine's cycle and time.
class OperatorTransport {
 public:
  virtual ~OperatorTransport() = default;
  virtual core::Status Receive(std::uint32_t cycle, std::uint64_t now_us,
                               std::uint8_t (&buffer)[core::link::kReceiveBufferBytes], std::size_t& size) = 0;
  virtual core::Status Send(std::uint32_t cycle, const std::uint8_t (&frame)[core::link::kReturnFrameBytes]) = 0;
};

struct HostRun {
  std::vector<std::uint8_t> table_image;  // the image bytes (copied into aligned storage)
  std::vector<std::uint8_t> run_script;   // a compiled scenario
  std::uint32_t expected_machine_id = 0;  // 0: the run script's, else this
  std::int32_t k_override_um = 0;         // > 0: requested instead of the script's k
  // Called once per cycle after the controller's telemetry, with the plant's
  // true joints, so the simulator can log, cut soil and draw.
  std::function<void(const core::TelemetryRecord&, const core::JointAngles& actual)> on_cycle;
  std::function<void(const std::string&)> on_log;
  // The warning output's and the incursion log's lines ("OUT ...", "INC ...",
  // hal/common/zone_lines.hpp), exactly as a board prints them, in order
  // after the cycle's on_cycle.
  std::function<void(const std::string&)> on_zone_line;
  // Every return frame the controller sends, with its cycle.
  std::function<void(std::uint32_t cycle, const std::uint8_t (&frame)[core::link::kReturnFrameBytes])> on_return_frame;

  // Null: the run script's operator sends the frames. Else this transport,
  // and the script only sets the run (period, plant, k, link settings). A
  // script whose operator source is live (byte 76 = 1) needs a transport:
  // Configure refuses it without one (ConfigureError says so).
  OperatorTransport* operator_transport = nullptr;
  // Paced in real time (a live run): each cycle waits for its boundary on
  // the monotonic clock, and a late one steps the plant through the
  // periods it missed, as a board does. Otherwise time is virtual.
  bool real_time = false;
  // Set (from a signal handler, say) to end the run at the next cycle.
  const volatile std::sig_atomic_t* stop_requested = nullptr;

  // Failures to inject (hal/include/hal/hal.hpp says what each one means).
  // A failed read still reads the machine, so the plant's noise sequence
  // stays that of a run without it; a failed write does not reach the
  // machine; a failed telemetry record does not reach on_cycle.
  core::Status init_status = core::Status::kOk;  // what hal::Init returns
  InjectedFailure fail_read_joints;
  InjectedFailure fail_receive_operator;  // each receive call fails: the transport's fault
  InjectedFailure fail_write_setpoints;
  InjectedFailure fail_send_telemetry;
  InjectedFailure fail_send_incursion;
};

// Must be called before firmware::RunController(). Not kOk when the run
// script is refused, or is live without an operator transport
// (kFailedPrecondition); ConfigureError() then says why.
[[nodiscard]] core::Status Configure(HostRun& run);
// Why the last Configure failed; "" after one that succeeded.
const char* ConfigureError();

const SimulatedMachine& Machine();
// The configuration the controller runs with (k resolved as the firmware
// loop resolves it), and where its k came from.
const core::ControllerConfig& EffectiveConfig();
core::KSource EffectiveKSource();

}  // namespace hal::host
