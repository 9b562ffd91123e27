# Cortex-M7 (mps2-an500): Armv7E-M with the double-precision FPv5 unit, hard
# float ABI as an ECU would run it. The project's code has no float; the
# startup code still enables the FPU so that a library routine using it
# cannot fault.
set(STICKSLIP_CPU_FLAGS -mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard)
set(STICKSLIP_CPU_HAS_FPU ON)
