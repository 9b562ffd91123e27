# Cortex-M3 (mps2-an385): Armv7-M, no FPU. The soft-float ABI with no float
# code at all: the fixed-point core must need none, and the footprint report
# proves that no soft-float routine (__aeabi_f*, __aeabi_d*) is linked.
set(STICKSLIP_CPU_FLAGS -mcpu=cortex-m3 -mthumb -mfloat-abi=soft)
set(STICKSLIP_CPU_HAS_FPU OFF)
