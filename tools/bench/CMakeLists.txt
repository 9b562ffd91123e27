# Benchmarks against FCL (docs/performance.md).
#
# Google Benchmark and FCL are benchmark-only dependencies: found here and
# linked into these two programs only, never into core, hal or firmware.
# Without them the benchmark is skipped (tools/dev bench installs them).

# The scene (table image + exact solids) and the three constructed cycles,
# shared by the benchmark and the callgrind driver. No FCL in here.
add_library(stickslip_bench_scene STATIC scene.cpp cases.cpp fast_path_check.cpp)
target_link_libraries(stickslip_bench_scene PUBLIC stickslip_tool_common PRIVATE stickslip_warnings)
# The reference site and machine, when the table tools' libraries are built.
if(TARGET stickslip_site AND TARGET stickslip_machine)
  target_link_libraries(stickslip_bench_scene PUBLIC stickslip_image_compose stickslip_site stickslip_machine)
  target_compile_definitions(stickslip_bench_scene PRIVATE STICKSLIP_BENCH_HAVE_REFERENCE=1)
  set(STICKSLIP_BENCH_REFERENCE ON)
else()
  set(STICKSLIP_BENCH_REFERENCE OFF)
endif()

# One step under callgrind (needs nothing but the core and the scene).
add_executable(stickslip-bench-cycle cycle_driver.cpp)
target_link_libraries(stickslip-bench-cycle PRIVATE stickslip_bench_scene stickslip_warnings)

# The synthetic survey site of the scale benchmark (survey_site_bench.sh);
# GDAL writes its GeoTIFF.
find_package(GDAL QUIET)
if(GDAL_FOUND)
  add_executable(stickslip-survey-site-gen survey_site_gen.cpp)
  target_link_libraries(stickslip-survey-site-gen PRIVATE stickslip_tool_common GDAL::GDAL stickslip_warnings)
endif()

find_package(benchmark QUIET)
find_package(fcl QUIET)
if(NOT benchmark_FOUND OR NOT fcl_FOUND)
  message(STATUS "stickslip-bench: skipped (needs libbenchmark-dev and libfcl-dev)")
  return()
endif()

add_library(stickslip_fcl_peer STATIC fcl_peer.cpp)
target_link_libraries(stickslip_fcl_peer PUBLIC stickslip_bench_scene PRIVATE fcl stickslip_warnings)

add_executable(stickslip-bench bench_main.cpp bench_report.cpp conservativeness.cpp)
target_link_libraries(stickslip-bench PRIVATE stickslip_fcl_peer benchmark::benchmark stickslip_warnings)

# CI: build it and run everything once, so it cannot rot. The smoke run
# asserts the constructed cycles and that every sphere's clearance is at most
# FCL's exact distance; it asserts no timing. It runs on the reference site
# (through the site library, at a coarse voxel) with the synthetic
# 957-sphere excavator: generating the reference machine takes about a minute
# in the debug build, and tools/machine has its own tests.
set(_smoke_scene --synthetic)
if(STICKSLIP_BENCH_REFERENCE)
  set(_smoke_scene --site ${PROJECT_SOURCE_DIR}/tools/reference/sites/paper-corner.json --synthetic-machine
                   --voxel 0.3)
endif()
add_test(NAME bench_smoke_against_fcl COMMAND stickslip-bench --smoke ${_smoke_scene})
# libfcl is not built with ASan: its std::vector annotations would be
# reported as container overflows across the library boundary.
set_tests_properties(bench_smoke_against_fcl PROPERTIES LABELS "bench" TIMEOUT 300
                     ENVIRONMENT "ASAN_OPTIONS=detect_container_overflow=0")
