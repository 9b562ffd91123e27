// A simulated operator station behind a lossy link, as a host
// OperatorTransport (hal/host/host_backend.hpp), in virtual time. It sends
// the run script's commands as command frames at its own rate (50 Hz by
// default, not every controller cycle), on its own send grid (a phase offset
// against the controller's cycle boundaries), with a one-way latency (fixed
// plus seeded jitter) and a loss model: each frame lost with a fixed
// probability, and/or nothing getting through from an outage time on. The
// machine's return frames come back over the same model.
//
// A frame is delivered in the first controller cycle whose time is at or
// after its arrival; several may arrive in one cycle, in arrival order.
// The station was switched on before the machine: its grid reaches back far
// enough that one frame has arrived by the controller's first cycle (as a
// real station that is already sending when the machine boots).
//
// The operator: with `recover`, a return frame showing the safe state with a
// link fault makes the station pause its script and send neutral with the
// acknowledge button for `ack_frames` frames, then resume the script where it
// paused. Without it the station plays the script regardless (the script's
// own acknowledge phases, if any, are sent as they come; its link_lost and
// link_fault flags are ignored: the loss model is the station's).
//
// Deterministic: one seed gives the same frames, drops and delays on every
// host (mt19937_64, its top 53 bits, no std distribution).
#pragma once

#include <csignal>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "core/link/link_frame.hpp"
#include "hal/common/run_script.hpp"
#include "hal/host/host_backend.hpp"

namespace tools::sim {

inline constexpr std::uint64_t kNoOutage = UINT64_MAX;

struct StationLinkModel {
  std::uint32_t send_interval_us = 20000;    // 50 Hz; 1 ms .. 1 s
  std::uint32_t phase_us = 0;                // the send grid's offset from the cycle boundaries, < send_interval_us
  std::uint32_t latency_us = 5000;           // one-way, fixed part; <= 1 s
  std::uint32_t jitter_us = 0;               // plus uniform in [0, jitter_us] per frame; <= 1 s
  double loss_rate = 0;                      // each frame, either way, lost with this probability; 0 .. 1
  std::uint64_t outage_from_us = kNoOutage;  // machine time from which nothing is sent through
  std::uint64_t seed = 1;
  std::uint64_t clock_offset_us = 1000000000;  // the station's clock: machine time plus this
};

struct StationOperator {
  bool recover = false;          // on a link fault: neutral + acknowledge, then resume
  std::uint32_t ack_frames = 5;  // frames of neutral + acknowledge; 1 .. 1000
};

// A command frame as it reached the controller.
struct StationDelivery {
  std::uint32_t sequence;
  std::int64_t sent_us;  // machine time; negative before the machine started
  std::int64_t arrival_us;
  std::uint32_t cycle;  // the controller cycle that received it
};

struct StationStats {
  std::uint32_t frames_sent = 0;
  std::uint32_t frames_lost = 0;  // the random loss
  std::uint32_t frames_cut = 0;   // the outage
  std::uint32_t frames_delivered = 0;
  std::uint32_t returns_sent = 0;     // by the machine
  std::uint32_t returns_lost = 0;     // random loss or outage
  std::uint32_t returns_seen = 0;     // reached the station before its last frame
  std::uint32_t returns_refused = 0;  // failed the return frame's decoder
  std::uint32_t recoveries = 0;       // times the operator acknowledged a link fault
  std::uint32_t ack_frames_sent = 0;
  std::uint64_t paused_us = 0;              // script time lost to recoveries
  std::uint64_t script_end_us = kNoOutage;  // machine time the script's last command was sent
};

class SimulatedStation final : public hal::host::OperatorTransport {
 public:
  // `script`: a compiled run script (its period maps script cycles to
  // time); the station plays its first `script_cycles` cycles (0: all),
  // then sends neutral. Throws ToolError on a refused script or a model
  // field out of range.
  SimulatedStation(std::vector<std::uint8_t> script, std::uint32_t machine_id, const StationLinkModel& link,
                   const StationOperator& op, std::uint32_t script_cycles = 0);

  core::Status Receive(std::uint32_t cycle, std::uint64_t now_us,
                       std::uint8_t (&buffer)[core::link::kReceiveBufferBytes], std::size_t& size) override;
  core::Status Send(std::uint32_t cycle, const std::uint8_t (&frame)[core::link::kReturnFrameBytes]) override;

  // Set once the script was sent to its end and `linger_us` more passed, so
  // a run may stop there (RunInputs::stop).
  void set_linger_us(std::uint64_t linger_us) { linger_us_ = linger_us; }
  const volatile std::sig_atomic_t* finished() const { return &finished_; }

  const std::vector<StationDelivery>& deliveries() const { return deliveries_; }
  const StationStats& stats() const { return stats_; }

 private:
  struct InFlight {
    std::int64_t arrival_us;
    std::int64_t sent_us;
    std::uint32_t sequence;
    std::uint8_t bytes[core::link::kCommandFrameBytes];
  };
  struct ReturnInFlight {
    std::int64_t arrival_us;
    core::link::ReturnFrame frame;
  };

  void SendUpTo(std::int64_t now_us);
  void SendOne(std::int64_t t_us);
  core::OperatorCommand NextCommand(std::int64_t t_us);
  void SeeReturnsUpTo(std::int64_t t_us);
  std::uint32_t DrawJitter(std::mt19937_64& rng) const;
  bool DrawLoss(std::mt19937_64& rng) const;
  bool InOutage(std::int64_t t_us) const;

  std::vector<std::uint8_t> script_bytes_;
  hal::RunScript script_{};
  std::uint32_t script_cycles_ = 0;
  std::uint32_t period_us_ = 0;
  std::uint32_t machine_id_ = 0;
  std::uint32_t station_id_ = 0;
  StationLinkModel link_;
  StationOperator op_;
  std::mt19937_64 command_rng_;  // the command frames' drops and delays
  std::mt19937_64 return_rng_;   // the return frames': a separate stream, so the machine's
                                 // answers never shift the command frames' draws
  std::int64_t next_send_us_ = 0;
  std::uint32_t next_sequence_ = 1;
  std::deque<InFlight> in_flight_;       // by arrival time
  std::deque<ReturnInFlight> returns_;   // by arrival time
  std::uint32_t ack_left_ = 0;           // frames of the recovery still to send
  std::uint32_t last_ack_sequence_ = 0;  // the last acknowledge frame's sequence
  std::uint64_t linger_us_ = 0;
  volatile std::sig_atomic_t finished_ = 0;
  std::vector<StationDelivery> deliveries_;
  StationStats stats_;
};

}  // namespace tools::sim
