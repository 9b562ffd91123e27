// Memory-mapped registers of the MPS2 boards used here (QEMU mps2-an385 and
// mps2-an500) and of the Armv7-M core: only what the board backend touches.
// Addresses: ARM's MPS2 FPGA image notes (AN385, AN500) and the Armv7-M ARM.
#pragma once

#include <cstdint>

namespace hal::mps2 {

inline volatile std::uint32_t& Reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

// Both FPGA images clock the core and the APB peripherals at 25 MHz (in
// QEMU too); SysTick counts core clocks.
inline constexpr std::uint32_t kCoreClockHz = 25000000;

// CMSDK APB UART0: the console (QEMU's -nographic stdio).
namespace uart0 {
inline constexpr std::uintptr_t kBase = 0x40004000;
inline constexpr std::uintptr_t kData = kBase + 0x00;
inline constexpr std::uintptr_t kState = kBase + 0x04;    // bit 0: TX buffer full
inline constexpr std::uintptr_t kCtrl = kBase + 0x08;     // bit 0: TX enable
inline constexpr std::uintptr_t kBaudDiv = kBase + 0x10;  // >= 16
inline constexpr std::uint32_t kStateTxFull = 1u << 0;
inline constexpr std::uint32_t kCtrlTxEnable = 1u << 0;
}  // namespace uart0

// CMSDK APB UART1: the operator link in a live run (QEMU's second -serial).
// At 0x40005000, receive interrupt IRQ 2 (transmit 3), on both boards (QEMU
// hw/arm/mps2.c: AN385 and AN500 alike). Its receive buffer holds one byte:
// a byte that arrives while it is full sets RX overrun (QEMU instead holds
// the byte back until it is read, and only then offers the next).
namespace uart1 {
inline constexpr std::uintptr_t kBase = 0x40005000;
inline constexpr std::uintptr_t kData = kBase + 0x00;
inline constexpr std::uintptr_t kState = kBase + 0x04;      // bit 0 TX full, 1 RX full, 3 RX overrun (W1C)
inline constexpr std::uintptr_t kCtrl = kBase + 0x08;       // bit 0 TX enable, 1 RX enable, 3 RX interrupt enable
inline constexpr std::uintptr_t kIntStatus = kBase + 0x0C;  // bit 1 RX interrupt (W1C)
inline constexpr std::uintptr_t kBaudDiv = kBase + 0x10;
inline constexpr std::uint32_t kStateTxFull = 1u << 0;
inline constexpr std::uint32_t kStateRxFull = 1u << 1;
inline constexpr std::uint32_t kStateRxOverrun = 1u << 3;
inline constexpr std::uint32_t kCtrlTxEnable = 1u << 0;
inline constexpr std::uint32_t kCtrlRxEnable = 1u << 1;
inline constexpr std::uint32_t kCtrlRxIntEnable = 1u << 3;
inline constexpr std::uint32_t kIntRx = 1u << 1;
inline constexpr int kRxIrq = 2;
}  // namespace uart1

// FPGA I/O (AN385 and AN500 alike, at 0x40028000; QEMU's mps2-fpgaio with
// its two user LEDs): the warning output. LED0 bits 0-1 hold the LEDs and
// read back what was written.
namespace fpgaio {
inline constexpr std::uintptr_t kBase = 0x40028000;
inline constexpr std::uintptr_t kLed0 = kBase + 0x00;
inline constexpr std::uint32_t kLedMask = 3u;
}  // namespace fpgaio

// NVIC: enabling an external interrupt.
namespace nvic {
inline constexpr std::uintptr_t kIser0 = 0xE000E100;  // bit n: enable IRQ n (0..31)
}  // namespace nvic

// CMSDK APB watchdog: first expiry raises NMI, which the firmware treats as
// a fault (safe state).
namespace watchdog {
inline constexpr std::uintptr_t kBase = 0x40008000;
inline constexpr std::uintptr_t kLoad = kBase + 0x000;
inline constexpr std::uintptr_t kCtrl = kBase + 0x008;    // bit 0 INTEN, bit 1 RESEN
inline constexpr std::uintptr_t kIntClr = kBase + 0x00C;  // any write: clear and reload
inline constexpr std::uintptr_t kLock = kBase + 0xC00;
inline constexpr std::uint32_t kUnlockKey = 0x1ACCE551u;
}  // namespace watchdog

// SysTick, the cycle timer.
namespace systick {
inline constexpr std::uintptr_t kCsr = 0xE000E010;  // bit 0 ENABLE, 1 TICKINT, 2 CLKSOURCE (core), 16 COUNTFLAG
inline constexpr std::uintptr_t kRvr = 0xE000E014;
inline constexpr std::uintptr_t kCvr = 0xE000E018;
inline constexpr std::uint32_t kEnable = 1u << 0;
inline constexpr std::uint32_t kTickInt = 1u << 1;
inline constexpr std::uint32_t kCoreClock = 1u << 2;
inline constexpr std::uint32_t kMaxReload = 0x00FFFFFFu;
}  // namespace systick

// System control block: fault status, for the fault report.
namespace scb {
inline constexpr std::uintptr_t kCpacr = 0xE000ED88;  // coprocessor access (FPU on M7)
inline constexpr std::uintptr_t kShcsr = 0xE000ED24;  // bits 16-18: enable MemManage, BusFault, UsageFault
inline constexpr std::uintptr_t kCfsr = 0xE000ED28;
inline constexpr std::uintptr_t kHfsr = 0xE000ED2C;
inline constexpr std::uintptr_t kMmfar = 0xE000ED34;
inline constexpr std::uintptr_t kBfar = 0xE000ED38;
inline constexpr std::uintptr_t kCcr = 0xE000ED14;  // bit 4: trap divide by zero
}  // namespace scb

}  // namespace hal::mps2
