cmake_minimum_required(VERSION 3.25)
project(stickslip VERSION 0.1.0 LANGUAGES C CXX ASM)

# One build tree is either the host (tools, simulator, tests) or one board.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(STICKSLIP_SANITIZE "Build host code with ASan and UBSan" OFF)
option(STICKSLIP_BOARD_TESTS "Host trees: build both board images and register their QEMU tests" ON)
option(STICKSLIP_FUZZ "Build the libFuzzer harnesses (clang only; instruments all host code)" OFF)

# The same warnings on every project target, host and board.
add_library(stickslip_warnings INTERFACE)
target_compile_options(stickslip_warnings INTERFACE -Wall -Wextra -Wconversion -Wshadow -Werror)

# What the controller code (core, hal backends for boards, firmware) may use.
add_library(stickslip_embedded_rules INTERFACE)
target_compile_options(stickslip_embedded_rules INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -fno-threadsafe-statics>)

if(STICKSLIP_SANITIZE AND NOT CMAKE_CROSSCOMPILING)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer needs coverage instrumentation in the code under test, not only
# in the harness: the whole host tree is built for it, as OSS-Fuzz does.
set(stickslip_fuzz_enabled OFF)
if(STICKSLIP_FUZZ AND NOT CMAKE_CROSSCOMPILING)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "STICKSLIP_FUZZ needs clang (libFuzzer); configure with the host-clang preset")
  endif()
  set(stickslip_fuzz_enabled ON)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      -fsanitize-coverage-ignorelist=${PROJECT_SOURCE_DIR}/host_tests/fuzz/coverage_ignorelist.txt)
  add_link_options(-fsanitize=address,undefined)
endif()

if(NOT CMAKE_CROSSCOMPILING)
  enable_testing()
endif()

if(CMAKE_CROSSCOMPILING)
  include(tools/cmake/board.cmake)  # CPU flags, target options, linker script
endif()

add_subdirectory(core)

if(CMAKE_CROSSCOMPILING)
  add_subdirectory(hal)
  add_subdirectory(hal/mps2)
  add_subdirectory(firmware)
  add_subdirectory(firmware/board)
else()
  add_subdirectory(hal)
  add_subdirectory(firmware)
  add_subdirectory(tools)
  add_subdirectory(host_tests)
  if(stickslip_fuzz_enabled)
    add_subdirectory(host_tests/fuzz)  # label "fuzz"
  endif()
endif()
