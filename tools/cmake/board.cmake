# Settings of a board build (a cross build for one MPS2 board), included by
# the top-level CMakeLists.txt when cross-compiling, before any target: the
# CPU file, the target-only compile and link options, the linker script and
# the board's options. The board presets (CMakePresets.json) set
# STICKSLIP_BOARD and the toolchain file.
set(STICKSLIP_BOARD "" CACHE STRING "Board to build for: mps2-an385 (Cortex-M3) or mps2-an500 (Cortex-M7)")
if(STICKSLIP_BOARD STREQUAL "mps2-an385")
  set(STICKSLIP_CPU cortex-m3)
elseif(STICKSLIP_BOARD STREQUAL "mps2-an500")
  set(STICKSLIP_CPU cortex-m7)
else()
  message(FATAL_ERROR "STICKSLIP_BOARD must be mps2-an385 or mps2-an500, found '${STICKSLIP_BOARD}' "
                      "(configure with a board preset: cmake --preset mps2-an385)")
endif()
include(${CMAKE_CURRENT_LIST_DIR}/cpu-${STICKSLIP_CPU}.cmake)

find_program(STICKSLIP_SIZE arm-none-eabi-size REQUIRED)

# Both boards share one memory map (code 4 MiB at 0, RAM 4 MiB at 0x20000000).
set(STICKSLIP_LINKER_SCRIPT ${PROJECT_SOURCE_DIR}/linker/mps2-zbt-ssram.ld)

option(STICKSLIP_SEMIHOSTING "End runs with a semihosting exit code (QEMU tests); off: park in the safe state" ON)
set(STICKSLIP_EXPECTED_MACHINE_ID "0" CACHE STRING
    "Machine id the firmware accepts when the run script names none (0: any; a real ECU sets its own)")
set(STICKSLIP_TABLE_IMAGE "" CACHE FILEPATH "Table image to embed in .table_image at link time (empty: erased slot)")
set(STICKSLIP_RUN_SCRIPT "" CACHE FILEPATH "Run script to embed in .run_script at link time (empty: erased slot)")

# Every object: the CPU, one section per function and datum so the linker
# drops what is unused, and per-function stack usage and call graphs for the
# footprint report (tools/firmware_report.sh reads the .su and .ci files).
add_compile_options(${STICKSLIP_CPU_FLAGS} -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su
                    $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions> $<$<COMPILE_LANGUAGE:CXX>:-fno-rtti>
                    $<$<COMPILE_LANGUAGE:CXX>:-fno-threadsafe-statics>)
# No C runtime and no libc: startup and the few mem* routines are ours
# (firmware/board), so malloc, operator new and _sbrk cannot be linked.
add_link_options(${STICKSLIP_CPU_FLAGS} -nostdlib -Wl,--gc-sections -Wl,--no-warn-rwx-segments)
add_compile_definitions(STICKSLIP_CPU_HAS_FPU=$<BOOL:${STICKSLIP_CPU_HAS_FPU}>)
