// Startup for the MPS2 boards (Armv7-M): the vector table, the reset handler
// (FPU on, .data copied, .bss zeroed, stack painted, constructors run, then
// main), and the fault handlers, which latch a fault code, command the safe
// state, say so on the UART and end the run (linker/mps2-zbt-ssram.ld has
// the memory map).
#include <cstdint>

#include "core/cycle/cycle_types.hpp"
#include "firmware/board/startup.hpp"
#include "hal/mps2/board.hpp"
#include "hal/mps2/mps2_registers.hpp"

extern "C" {
// Linker script symbols.
extern std::uint32_t __data_start[];
extern std::uint32_t __data_end[];
extern const std::uint32_t __data_load[];
extern std::uint32_t __bss_start[];
extern std::uint32_t __bss_end[];
extern std::uint32_t __stack_limit[];
extern std::uint32_t __stack_top[];
extern void (*const __init_array_start[])();
extern void (*const __init_array_end[])();

int main();
[[noreturn]] void Reset_Handler();
void Fault_Handler();
[[noreturn]] void FaultReport(const std::uint32_t* frame, std::uint32_t ipsr);
void Default_Handler();
// Handlers a backend may define; otherwise they are faults.
void SysTick_Handler() __attribute__((weak, alias("Default_Handler")));
void SVC_Handler() __attribute__((weak, alias("Default_Handler")));
void PendSV_Handler() __attribute__((weak, alias("Default_Handler")));
// UART1's receive interrupt: the live operator link (hal/mps2/link_uart.cpp),
// enabled only in a live run.
void LinkUartRx_Handler() __attribute__((weak, alias("Default_Handler")));
}

namespace {

using Handler = void (*)();
using hal::mps2::Reg;

// AN385 and AN500 route 32 external interrupts; only the link UART's receive
// interrupt is ever enabled (in a live run), and any other that fires is a fault.
constexpr int kExternalIrqs = 32;

struct VectorTable {
  const void* initial_sp;
  Handler exceptions[15];
  Handler irqs[kExternalIrqs];
};

constexpr VectorTable MakeVectorTable() {
  VectorTable t{__stack_top, {}, {}};
  t.exceptions[0] = Reset_Handler;
  t.exceptions[1] = Fault_Handler;  // NMI: the watchdog
  t.exceptions[2] = Fault_Handler;  // HardFault
  t.exceptions[3] = Fault_Handler;  // MemManage
  t.exceptions[4] = Fault_Handler;  // BusFault
  t.exceptions[5] = Fault_Handler;  // UsageFault
  t.exceptions[10] = SVC_Handler;
  t.exceptions[11] = Default_Handler;  // DebugMonitor
  t.exceptions[13] = PendSV_Handler;
  t.exceptions[14] = SysTick_Handler;
  for (auto& irq : t.irqs) irq = Default_Handler;
  t.irqs[hal::mps2::uart1::kRxIrq] = LinkUartRx_Handler;
  return t;
}

__attribute__((section(".vectors"), used)) constinit const VectorTable kVectors = MakeVectorTable();

// The part of the stack that is painted at reset and measured at the end of
// the run: far more than the cycle needs (see out/firmware/report.md).
constexpr std::uint32_t kPaintedStackBytes = 64 * 1024;
constexpr std::uint32_t kStackPaint = 0x5AC57AC5u;

std::uint32_t* PaintBottom() {
  const auto top = reinterpret_cast<std::uintptr_t>(__stack_top);
  const auto limit = reinterpret_cast<std::uintptr_t>(__stack_limit);
  const std::uintptr_t bottom = top - limit > kPaintedStackBytes ? top - kPaintedStackBytes : limit;
  return reinterpret_cast<std::uint32_t*>(bottom);
}

}  // namespace

namespace firmware::board {

std::uint32_t StackHighWaterBytes() {
  const std::uint32_t* p = PaintBottom();
  const std::uint32_t* top = __stack_top;
  std::uint32_t untouched = 0;
  for (; p < top && *p == kStackPaint; ++p) ++untouched;
  const auto painted = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(top) -
                                                  reinterpret_cast<std::uintptr_t>(PaintBottom()));
  return painted - 4 * untouched;
}

std::uint32_t StackCapacityBytes() {
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(__stack_top) -
                                    reinterpret_cast<std::uintptr_t>(__stack_limit));
}

}  // namespace firmware::board

extern "C" [[noreturn]] void Reset_Handler() {
#if defined(STICKSLIP_CPU_HAS_FPU) && STICKSLIP_CPU_HAS_FPU
  // CP10 and CP11 full access: nothing of ours uses the FPU, but a hard-float
  // library routine must not fault if it does.
  Reg(hal::mps2::scb::kCpacr) = Reg(hal::mps2::scb::kCpacr) | (0xFu << 20);
  __asm__ volatile("dsb\n\tisb" ::: "memory");
#endif
  // .data from its flash image, .bss to zero. Word loops over linker symbols.
  const std::uint32_t* src = __data_load;
  for (std::uint32_t* dst = __data_start; dst < __data_end;) *dst++ = *src++;
  for (std::uint32_t* dst = __bss_start; dst < __bss_end;) *dst++ = 0;

  // Paint the stack below our own frame, for the high-water mark.
  std::uint32_t* here = nullptr;
  __asm__ volatile("mov %0, sp" : "=r"(here));
  for (std::uint32_t* p = PaintBottom(); p < here - 16;) *p++ = kStackPaint;

  // Separate MemManage, BusFault and UsageFault exceptions (their own status
  // in CFSR), and trap integer division by zero instead of returning 0.
  Reg(hal::mps2::scb::kShcsr) = Reg(hal::mps2::scb::kShcsr) | (7u << 16);
  Reg(hal::mps2::scb::kCcr) = Reg(hal::mps2::scb::kCcr) | (1u << 4);
  hal::mps2::ConsoleInit();

  for (void (*const* ctor)() = __init_array_start; ctor < __init_array_end; ++ctor) (*ctor)();

  hal::mps2::Exit(main());
}

// Every fault lands here with the stacked frame of the code it interrupted.
extern "C" __attribute__((naked)) void Fault_Handler() {
  __asm__ volatile(
      "tst lr, #4\n\t"
      "ite eq\n\t"
      "mrseq r0, msp\n\t"
      "mrsne r0, psp\n\t"
      "mrs r1, ipsr\n\t"
      "b FaultReport\n\t");
}

extern "C" [[noreturn]] void FaultReport(const std::uint32_t* frame, std::uint32_t ipsr) {
  const std::uint32_t exception = ipsr & 0x1FFu;
  // The NMI is wired to the watchdog on both boards.
  const core::FaultCode code = exception == 2 ? core::FaultCode::kWatchdog : core::FaultCode::kHardFault;
  // The frame is only trusted if it lies in RAM (a stack overflow may not).
  const auto f = reinterpret_cast<std::uintptr_t>(frame);
  const bool frame_ok =
      f >= reinterpret_cast<std::uintptr_t>(__stack_limit) && f + 32 <= reinterpret_cast<std::uintptr_t>(__stack_top);
  hal::mps2::LatchCpuFault(code, exception, frame_ok ? frame[6] : 0u);
  hal::mps2::Exit(code == core::FaultCode::kWatchdog ? hal::mps2::kExitWatchdog : hal::mps2::kExitCpuFault);
}

// An interrupt nobody enabled: treat it as a fault.
extern "C" void Default_Handler() {
  std::uint32_t ipsr = 0;
  __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
  hal::mps2::LatchCpuFault(core::FaultCode::kHardFault, ipsr & 0x1FFu, 0);
  hal::mps2::Exit(hal::mps2::kExitCpuFault);
}
