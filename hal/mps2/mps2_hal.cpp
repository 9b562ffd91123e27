// The HAL on the MPS2 boards in QEMU (mps2-an385, mps2-an500).
//
// - Cycle timer: SysTick on the core clock, one interrupt per period;
//   WaitForNextCycle sleeps (WFI) until the next boundary, so the period is
//   real (virtual) time. Missed boundaries are counted, and the plant and
//   the script move on by one period each, so an overrun shows in the time
//   the controller sees.
// - Machine: no excavator is wired to a QEMU board, so the joints and the
//   operator are hal::SimulatedMachine (hal/common), exactly the integer
//   plant and script player the host HAL uses: the same tables and script
//   give bit-identical telemetry on host and board.
// - Operator: the run script is EMBEDDED in flash (the .run_script slot at
//   0x001C0000, linker/mps2-zbt-ssram.ld). Its station sends the frames,
//   unless its operator source (byte 76) is live: then they come on UART1
//   (hal/mps2/link_uart.hpp), and the return frames go back on it; the
//   script still sets the run (cycles, period, plant, k, station, timeout).
// - Tables: the .table_image slot at 0x00200000; the image header says how
//   many of its 2 MiB are valid.
// - Console and telemetry: CMSDK UART0, one "TLM <hex>" line per cycle,
//   then one "CST <ticks>" line: SysTick ticks spent in core::Step, between
//   the loop's StepCostBegin and StepCostEnd. A UART that stays full past
//   the console's bounded wait fails SendTelemetry. The warning output's
//   changes ("OUT ...") and the incursion log ("INC ...") go there too.
// - Warning output: the FPGA I/O's user LEDs (LED0 at 0x40028000), read
//   back after each write; the OUT line shows what the register holds.
// - Watchdog: CMSDK APB watchdog, 8 periods, NMI on expiry (a fault);
//   windowed in software: the window opens when the loop has taken the
//   cycle's period boundary (WaitForNextCycle), so a second kick within one
//   cycle comes too early and is a fault as well.
#include <cstddef>
#include <cstdint>

#include "core/cycle/telemetry_codec.hpp"
#include "core/tables/tables_view.hpp"
#include "hal/common/simulated_machine.hpp"
#include "hal/hal.hpp"
#include "hal/common/text_line.hpp"
#include "hal/common/zone_lines.hpp"
#include "hal/mps2/board.hpp"
#include "hal/mps2/link_uart.hpp"
#include "hal/mps2/mps2_registers.hpp"

#ifndef STICKSLIP_BOARD_NAME
#define STICKSLIP_BOARD_NAME "mps2"
#endif
#ifndef STICKSLIP_EXPECTED_MACHINE_ID
#define STICKSLIP_EXPECTED_MACHINE_ID 0u
#endif

// The fixed flash slots (linker/mps2-zbt-ssram.ld). Sizes are absolute
// linker symbols: their addresses are the values.
extern "C" const std::uint8_t __run_script_slot[];
extern "C" const std::uint8_t __run_script_slot_bytes[];
extern "C" const std::uint8_t __table_image_slot[];
extern "C" const std::uint8_t __table_image_slot_bytes[];

namespace hal {
namespace {

using mps2::Reg;

// A boundary is late by this many periods before the plant stops catching
// up (the controller has latched an overrun long before).
constexpr std::uint32_t kMaxCatchUpPeriods = 1000;
// Watchdog timeout in periods of the 25 MHz clock. (Under QEMU's -icount
// this timer was seen to count twice as fast: still 4 periods of slack.)
constexpr std::uint32_t kWatchdogPeriods = 8;
// 20 µs: 500 SysTick ticks, well above the interrupt's own cost, and short
// enough that the overrun test can provoke one with an ordinary cycle.
constexpr std::uint32_t kMinPeriodUs = 20;

struct StepCost {
  std::uint32_t samples;
  std::uint32_t min_ticks;
  std::uint32_t max_ticks;
  std::uint32_t max_cycle;
  std::uint64_t total_ticks;
};

struct Board {
  bool initialised;
  core::Status init_status;
  bool script_ok;
  bool live;  // the operator's frames come on the link UART
  SimulatedMachine machine;
  std::uint32_t period_us;
  std::uint32_t period_ticks;
  bool timer_started;
  std::uint32_t consumed_boundaries;
  // Step cost: SysTick from StepCostBegin to StepCostEnd, which the loop
  // calls right after the last read before core::Step and right before the
  // first write after it.
  bool step_open;
  std::uint32_t step_start_cvr;
  std::uint32_t step_start_boundaries;
  StepCost cost;
  std::uint32_t last_step_ticks;
  std::uint32_t telemetry_lines;
  std::uint32_t setpoint_writes;
  std::uint32_t safe_state_holds;
  std::uint32_t overruns;
  bool summary_printed;
  bool lamp_set;  // the warning output was set at least once
  std::uint32_t lamp_bits;
  core::FaultCode cpu_fault;
  // The window: the boundaries WaitForNextCycle had consumed at the last kick.
  bool kicked;
  std::uint32_t kick_boundaries;
};

Board g_board;
core::TablesView g_plant_view;  // static: far too big for a small stack
volatile std::uint32_t g_boundaries = 0;

const std::uint8_t* ScriptSlot(std::size_t& bytes) {
  bytes = reinterpret_cast<std::uintptr_t>(__run_script_slot_bytes);
  return __run_script_slot;
}

void StartCycleTimer() {
  Reg(mps2::systick::kCsr) = 0;
  Reg(mps2::systick::kRvr) = g_board.period_ticks - 1;
  Reg(mps2::systick::kCvr) = 0;  // any write clears: the first period starts now
  Reg(mps2::systick::kCsr) = mps2::systick::kEnable | mps2::systick::kTickInt | mps2::systick::kCoreClock;
}

void StartWatchdog() {
  Reg(mps2::watchdog::kLock) = mps2::watchdog::kUnlockKey;
  Reg(mps2::watchdog::kLoad) = g_board.period_ticks * kWatchdogPeriods;
  Reg(mps2::watchdog::kCtrl) = 1;  // INTEN: expiry raises NMI
  Reg(mps2::watchdog::kLock) = 0;
}

void StopWatchdog() {
  Reg(mps2::watchdog::kLock) = mps2::watchdog::kUnlockKey;
  Reg(mps2::watchdog::kCtrl) = 0;
  Reg(mps2::watchdog::kLock) = 0;
}

// SysTick ticks since the step began; SysTick counts down from
// period_ticks - 1 and each wrap is one boundary.
std::uint32_t StepTicksNow() {
  const std::uint32_t cvr = Reg(mps2::systick::kCvr);
  const std::uint32_t wraps = g_boundaries - g_board.step_start_boundaries;
  const std::int64_t ticks = std::int64_t{wraps} * g_board.period_ticks + g_board.step_start_cvr - cvr;
  return ticks < 0 ? 0u : static_cast<std::uint32_t>(ticks);
}

void CloseStep() {
  if (!g_board.step_open) return;
  g_board.step_open = false;
  const std::uint32_t ticks = StepTicksNow();
  StepCost& c = g_board.cost;
  if (c.samples == 0 || ticks < c.min_ticks) c.min_ticks = ticks;
  if (c.samples == 0 || ticks > c.max_ticks) {
    c.max_ticks = ticks;
    c.max_cycle = g_board.machine.cycle();
  }
  c.total_ticks += ticks;
  ++c.samples;
  g_board.last_step_ticks = ticks;
}

void LogSettings(const RunSettings& rs) {
  mps2::ConsoleWriteLine(TextLine()
                             .Text("run script: ")
                             .Dec(rs.cycle_count)
                             .Text(" cycles of ")
                             .Dec(rs.period_us)
                             .Text(" us, k ")
                             .Dec(static_cast<std::uint32_t>(rs.k_um))
                             .Text(" um, machine ")
                             .Hex32(rs.machine_id)
                             .Text(" (embedded at ")
                             .Hex32(static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(__run_script_slot)))
                             .Text(")")
                             .c_str());
}

}  // namespace

core::Status Init() {
  Board& b = g_board;
  if (b.initialised) return b.init_status;
  b.initialised = true;
  mps2::ConsoleInit();
  mps2::ConsoleWriteLine("stickslip firmware on " STICKSLIP_BOARD_NAME ": boot");

  // The plant's rate limits come from the image's kinematics, exactly as on
  // the host (hal/host): any machine id, defaults if the image is invalid.
  std::size_t image_bytes = 0;
  const std::uint8_t* image = TableImage(image_bytes);
  core::ImageFault fault = core::ImageFault::kNone;
  core::ExcavatorParams params{};
  const bool image_ok =
      core::ParseTablesImage(image, image_bytes, core::kAnyMachine, g_plant_view, fault) == core::Status::kOk;
  if (image_ok && g_plant_view.has_kinematics) params = g_plant_view.kinematics;

  std::size_t script_bytes = 0;
  const std::uint8_t* script = ScriptSlot(script_bytes);
  // The script's operator addresses the machine the image is for.
  const std::uint32_t addressed = image_ok ? g_plant_view.info.machine_id : ExpectedMachineId();
  b.script_ok = b.machine.Init(script, script_bytes, params, addressed) == core::Status::kOk;
  b.init_status = core::Status::kOk;
  b.period_us = 10000;
  if (!b.script_ok) {
    mps2::ConsoleWriteLine(TextLine().Text("RUN SCRIPT REJECTED: ").Text(b.machine.script().error()).c_str());
    b.init_status = core::Status::kFailedPrecondition;
  } else {
    const RunSettings& rs = b.machine.script().settings();
    LogSettings(rs);
    const std::uint64_t ticks = std::uint64_t{rs.period_us} * (mps2::kCoreClockHz / 1000000u);
    if (rs.period_us < kMinPeriodUs || ticks - 1 > mps2::systick::kMaxReload) {
      mps2::ConsoleWriteLine("RUN SCRIPT REJECTED: period outside 20 us .. 671 ms (SysTick range)");
      b.init_status = core::Status::kOutOfRange;
    } else {
      b.period_us = rs.period_us;
    }
    b.live = rs.link.source == RunOperatorSource::kLive;
    if (b.live) mps2::LinkUartInit();
  }
  b.period_ticks = b.period_us * (mps2::kCoreClockHz / 1000000u);
  return b.init_status;
}

const std::uint8_t* TableImage(std::size_t& size_bytes) {
  size_bytes = reinterpret_cast<std::uintptr_t>(__table_image_slot_bytes);
  return __table_image_slot;
}

std::uint32_t ExpectedMachineId() {
  const std::uint32_t from_script = g_board.machine.script().settings().machine_id;
  return from_script != 0 ? from_script : static_cast<std::uint32_t>(STICKSLIP_EXPECTED_MACHINE_ID);
}

void AdjustControllerConfig(core::ControllerConfig& config) {
  // The same adjustments as the host HAL, so both run one configuration.
  if (!g_board.script_ok) return;
  const RunSettings& rs = g_board.machine.script().settings();
  ApplyRunSettings(rs, config);
  config.period_us = g_board.period_us;
}

core::Status ReadJoints(core::JointAngles& out) { return g_board.machine.ReadJoints(out); }

void AdjustLinkConfig(core::link::LinkConfig& config) {
  if (g_board.script_ok) ApplyRunLinkSettings(g_board.machine.script().settings(), config);
}

core::Status ReceiveOperatorFrame(std::uint8_t (&buffer)[core::link::kReceiveBufferBytes], std::size_t& size) {
  if (g_board.live) return mps2::LinkUartReceive(g_board.machine.cycle(), buffer, size);
  return g_board.machine.ReceiveOperatorFrame(buffer, size);
}

// A scripted run has no station to answer: the frame is made (and its cost
// paid) as in a live run, and dropped here.
core::Status SendReturnFrame(const std::uint8_t (&frame)[core::link::kReturnFrameBytes]) {
  return g_board.live ? mps2::LinkUartSend(frame) : core::Status::kOk;
}

void StepCostBegin() {
  g_board.step_start_boundaries = g_boundaries;
  g_board.step_start_cvr = Reg(mps2::systick::kCvr);
  g_board.step_open = g_board.timer_started;
}

void StepCostEnd() { CloseStep(); }

core::Status WriteSetpoints(const core::JointAngles& setpoints) {
  // A latched CPU fault holds for good: the write does not happen.
  if (g_board.cpu_fault != core::FaultCode::kNone) return core::Status::kFailedPrecondition;
  g_board.machine.WriteSetpoints(setpoints);
  ++g_board.setpoint_writes;
  return core::Status::kOk;
}

void CommandSafeState() {
  g_board.machine.CommandSafeState();
  ++g_board.safe_state_holds;
}

std::uint64_t WaitForNextCycle() {
  Board& b = g_board;
  if (!b.timer_started) {
    // The cycle grid starts with the first cycle, after the boot checks.
    b.timer_started = true;
    b.consumed_boundaries = 0;
    g_boundaries = 0;
    StartCycleTimer();
    StartWatchdog();
    if (b.live) mps2::LinkUartStartCycle();
    return b.machine.AdvanceCycle();
  }
  // Sleep until a boundary. Interrupts are masked around the check so that a
  // tick between the check and WFI still wakes the core (WFI wakes on a
  // pending interrupt even with PRIMASK set).
  for (;;) {
    __asm__ volatile("cpsid i" ::: "memory");
    const bool due = g_boundaries != b.consumed_boundaries;
    if (!due) __asm__ volatile("wfi" ::: "memory");
    __asm__ volatile("cpsie i" ::: "memory");
    if (due) break;
  }
  const std::uint32_t now = g_boundaries;
  const std::uint32_t elapsed = now - b.consumed_boundaries;
  b.consumed_boundaries = now;
  if (elapsed > 1) ++b.overruns;
  std::uint64_t time_us = 0;
  for (std::uint32_t i = 0; i < elapsed && i < kMaxCatchUpPeriods; ++i) time_us = b.machine.AdvanceCycle();
  if (b.live) mps2::LinkUartStartCycle();
  return time_us;
}

void KickWatchdog() {
  Board& b = g_board;
  if (!b.timer_started) return;
  if (b.kicked && b.consumed_boundaries == b.kick_boundaries) mps2::EarlyKickFault(b.consumed_boundaries);
  b.kicked = true;
  b.kick_boundaries = b.consumed_boundaries;
  // The watchdog ignores every write while locked.
  Reg(mps2::watchdog::kLock) = mps2::watchdog::kUnlockKey;
  Reg(mps2::watchdog::kIntClr) = 1;  // clears and reloads the count
  Reg(mps2::watchdog::kLock) = 0;
}

core::Status SendTelemetry(const core::TelemetryRecord& record) {
  std::uint8_t bytes[core::kTelemetryBytes];
  char hex[2 * core::kTelemetryBytes + 1];
  core::EncodeTelemetry(record, bytes);
  core::TelemetryToHex(bytes, hex);
  bool sent = mps2::ConsoleWrite("TLM ");
  sent = mps2::ConsoleWriteLine(hex) && sent;
  // The step's cost this cycle, in SysTick ticks (see PrintRunSummary).
  sent = mps2::ConsoleWriteLine(TextLine().Text("CST ").Dec(g_board.last_step_ticks).c_str()) && sent;
  g_board.last_step_ticks = 0;
  ++g_board.telemetry_lines;
  return sent ? core::Status::kOk : core::Status::kResourceExhausted;
}

void SetWarningOutput(core::Zone zone) {
  Board& b = g_board;
  const std::uint32_t bits = WarningLampBits(zone);
  Reg(mps2::fpgaio::kLed0) = bits;
  // What the LEDs show, not what was meant: a line on every change of the register.
  const std::uint32_t shown = Reg(mps2::fpgaio::kLed0) & mps2::fpgaio::kLedMask;
  if (b.lamp_set && shown == b.lamp_bits) return;
  b.lamp_set = true;
  b.lamp_bits = shown;
  mps2::ConsoleWriteLine(WarningOutputLine(zone, shown).c_str());
}

core::Status SendIncursion(const core::IncursionEntry& entry, std::uint32_t overflow) {
  const bool sent = mps2::ConsoleWriteLine(IncursionLine(entry, overflow).c_str());
  return sent ? core::Status::kOk : core::Status::kResourceExhausted;
}

void Log(const char* text) { mps2::ConsoleWriteLine(text); }

bool KeepRunning() {
  const bool more = g_board.cpu_fault == core::FaultCode::kNone && g_board.machine.KeepRunning();
  if (!more && !g_board.summary_printed) {
    StopWatchdog();
    mps2::PrintRunSummary();
  }
  return more;
}

namespace mps2 {

void PrintRunSummary() {
  Board& b = g_board;
  b.summary_printed = true;
  ConsoleWriteLine(TextLine()
                       .Text("RUN END cycles=")
                       .Dec(b.telemetry_lines)
                       .Text(" overruns=")
                       .Dec(b.overruns)
                       .Text(" setpoint_writes=")
                       .Dec(b.setpoint_writes)
                       .Text(" safe_state_holds=")
                       .Dec(b.safe_state_holds)
                       .Text(" end")
                       .c_str());
  if (b.live) LinkUartPrintSummary();
  const StepCost& c = b.cost;
  // One SysTick tick is one core clock (25 MHz): 40 ns, which under QEMU's
  // -icount shift=0 (1 ns per instruction) is 40 instructions.
  ConsoleWriteLine(TextLine()
                       .Text("STEP COST ticks: samples=")
                       .Dec(c.samples)
                       .Text(" min=")
                       .Dec(c.min_ticks)
                       .Text(" max=")
                       .Dec(c.max_ticks)
                       .Text(" max_cycle=")
                       .Dec(c.max_cycle)
                       .Text(" mean=")
                       .Dec(c.samples == 0 ? 0 : c.total_ticks / c.samples)
                       .Text(" ns_per_tick=")
                       .Dec(1000000000u / kCoreClockHz)
                       .c_str());
}

namespace {

void LatchAndHold(core::FaultCode code) {
  Board& b = g_board;
  if (b.cpu_fault == core::FaultCode::kNone) b.cpu_fault = code;
  b.machine.CommandSafeState();  // valves centred before anything else
  ++b.safe_state_holds;
  ConsoleInit();
}

}  // namespace

void EarlyKickFault(std::uint32_t boundaries) {
  // A windowed watchdog resets on a kick before its window: the same end as
  // its expiry (kExitWatchdog), with the reason on the console.
  LatchAndHold(core::FaultCode::kWatchdog);
  ConsoleWriteLine(TextLine()
                       .Text("FAULT watchdog: early kick, a second one before period boundary ")
                       .Dec(boundaries + 1)
                       .Text(" (the window opens at each boundary)")
                       .c_str());
  ConsoleWriteLine("FAULT: safe state commanded and latched; motion disabled");
  Exit(kExitWatchdog);
}

core::FaultCode LatchCpuFault(core::FaultCode code, std::uint32_t exception_number, std::uint32_t faulting_pc) {
  Board& b = g_board;
  LatchAndHold(code);
  ConsoleWriteLine(TextLine()
                       .Text("FAULT ")
                       .Text(core::FaultCodeName(code))
                       .Text(": exception ")
                       .Dec(exception_number)
                       .Text(" pc ")
                       .Hex32(faulting_pc)
                       .Text(" cfsr ")
                       .Hex32(Reg(scb::kCfsr))
                       .Text(" hfsr ")
                       .Hex32(Reg(scb::kHfsr))
                       .Text(" bfar ")
                       .Hex32(Reg(scb::kBfar))
                       .c_str());
  ConsoleWriteLine("FAULT: safe state commanded and latched; motion disabled");
  return b.cpu_fault;
}

core::FaultCode LatchedCpuFault() { return g_board.cpu_fault; }

}  // namespace mps2
}  // namespace hal

// The cycle timer's interrupt: count boundaries; the loop does the rest.
extern "C" void SysTick_Handler() { hal::g_boundaries = hal::g_boundaries + 1; }
