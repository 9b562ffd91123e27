// The cycle's work budget: a hard cap on the clearance and pose work one
// cycle does, so that the worst case per cycle is a figure of the
// configuration, not of what the operator happens to command.
//
// The work is counted in work units, upper bounds of Cortex-M7 instructions
// per kind of work (core/clearance/clearance.hpp, kWorkPer*): a sphere's
// voxel read in a pass, a brick lookup (the bucket's only), a neighbour
// read of Λ, the normals or the band, a candidate pose (IK and FK), a
// self-collision pair test. Every such piece of the cycle counts: the
// monitor's pass and pose, the approach band, f_r at the reference, the
// candidate, Λ, the normals and the slide's re-checks. The monitor and f_r always complete; everything else stops at
// the next cluster of 16 spheres, contact sphere or pose once the budget is
// reached. A decision that does not fit is deferred: the machine holds its
// setpoint (zero motion, which is always safe) and the next cycle continues
// the same decision from where it stopped (FilterProgress,
// core/filter/filter.hpp) on the command latched by the cycle that started
// it. Partial results decide nothing.
#pragma once

#include <cstdint>

#include "core/cycle/cycle_types.hpp"
#include "core/fixed/angle.hpp"
#include "core/fixed/length.hpp"
#include "core/model/sphere_model.hpp"

namespace core {

struct ControllerConfig;

// The default budget (ControllerConfig::cycle_work_budget = 0), in work
// units. With the cycle's fixed work (the ROM test's slice, the link's
// frames, the sensor checks, telemetry: about 25,000 M7 instructions) it
// keeps the Cortex-M7 cycle within 200,000 instructions (docs/cycle-budget.md,
// "The work budget", measured on the boards' paper-size model and on the
// three reference digs).
inline constexpr std::uint32_t kDefaultCycleWorkBudget = 155000;

// The largest single step a continued decision must fit: one whole culled
// pass with its pose, Λ over every bucket sphere, or the approach band. A
// budget at least this large completes at least one step in every cycle
// whose monitor is proven by the last setpoint, which a held machine
// reaches: so every deferred decision is taken within a bounded number of
// cycles (at most 8 steps: band, candidate, Λ, normals, four re-checks).
std::uint32_t MinCycleWorkBudget(const ManipulatorModel& model);

// The budget the controller uses: the configured one (the default for 0),
// raised to MinCycleWorkBudget when it is smaller.
std::uint32_t CycleWorkBudget(const ControllerConfig& config, const ManipulatorModel& model);

// A deferred decision, kept between cycles with the filter's FilterProgress.
struct PendingDecision {
  bool active = false;
  JointAngles at_setpoint{};  // it continues only from this same held setpoint
  Vec3Um command_um{};        // the operator's command that started it, latched:
  BinaryAngle curl_step{};    // ΔX_I and the curl step
  bool band_done = false;     // the approach band ran: `banded_um` replaces the command
  Vec3Um banded_um{};
  std::uint16_t approach_scale = 0;
};

}  // namespace core
