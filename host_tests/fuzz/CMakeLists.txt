# libFuzzer harnesses, one per parser of untrusted input, each followed by
# what consumes the parsed result (the controller, the firmware loop, map
# generation). Built by the host-clang preset (STICKSLIP_FUZZ=ON), where the
# whole tree carries coverage, ASan and UBSan. CTest runs each for a fixed,
# small number of executions (label fuzz); tools/dev fuzz runs the long
# campaigns. fuzzers.txt lists them for tools/dev.
set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(fuzz_seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
set(reference ${PROJECT_SOURCE_DIR}/tools/reference)
set(fuzz_manifest ${CMAKE_CURRENT_BINARY_DIR}/fuzzers.txt)
file(WRITE ${fuzz_manifest} "# name binary max_len seed_dirs... (written by host_tests/fuzz/CMakeLists.txt)\n")

# The binary seeds (images, run scripts), generated from committed sources.
add_executable(stickslip-fuzz-seeds seeds.cpp)
target_link_libraries(stickslip-fuzz-seeds PRIVATE stickslip_test_support stickslip_sim stickslip_warnings)
target_include_directories(stickslip-fuzz-seeds PRIVATE ${PROJECT_SOURCE_DIR})
file(GLOB_RECURSE fuzz_seed_sources CONFIGURE_DEPENDS ${reference}/scenarios/*.json)
add_custom_command(OUTPUT ${fuzz_seeds}/stamp
  COMMAND stickslip-fuzz-seeds ${fuzz_seeds} ${PROJECT_SOURCE_DIR}
  COMMAND ${CMAKE_COMMAND} -E touch ${fuzz_seeds}/stamp
  DEPENDS stickslip-fuzz-seeds ${fuzz_seed_sources}
          ${PROJECT_SOURCE_DIR}/host_tests/firmware/data/fw_demo_scenario.json
          ${PROJECT_SOURCE_DIR}/host_tests/tools/sim/data/corner_test.json
  COMMENT "Fuzz seeds: small table images and run scripts")
add_custom_target(stickslip_fuzz_seeds ALL DEPENDS ${fuzz_seeds}/stamp)
add_custom_target(stickslip_fuzzers)  # every harness: what tools/dev fuzz builds

# stickslip_add_fuzzer(NAME SOURCE src LIBS libs... MAX_LEN bytes RUNS n SEEDS dirs...)
# Committed regression and seed inputs live in corpus/NAME.
function(stickslip_add_fuzzer name)
  cmake_parse_arguments(ARG "" "SOURCE;MAX_LEN;RUNS" "LIBS;SEEDS" ${ARGN})
  set(target stickslip-fuzz-${name})
  add_executable(${target} ${ARG_SOURCE})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} stickslip_warnings)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE STICKSLIP_FUZZ_DATA_DIR="${fuzz_dir}/data"
                                               STICKSLIP_FUZZ_REFERENCE_DIR="${reference}")
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(${target} stickslip_fuzz_seeds)
  add_dependencies(stickslip_fuzzers ${target})
  set(seeds ${fuzz_dir}/corpus/${name} ${ARG_SEEDS})
  add_test(NAME fuzz_${name}
           COMMAND bash ${fuzz_dir}/run_fuzzer.sh $<TARGET_FILE:${target}> ${CMAKE_CURRENT_BINARY_DIR}/ctest/${name}
                   ${ARG_MAX_LEN} ${seeds} -- -runs=${ARG_RUNS} -seed=1)
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz)
  string(JOIN " " seed_list ${seeds})
  file(APPEND ${fuzz_manifest} "${name} ${CMAKE_CURRENT_BINARY_DIR}/${target} ${ARG_MAX_LEN} ${seed_list}\n")
endfunction()

stickslip_add_fuzzer(image SOURCE image_fuzz.cpp LIBS stickslip_core MAX_LEN 4096 RUNS 20000
                     SEEDS ${fuzz_seeds}/image)
stickslip_add_fuzzer(run_script SOURCE run_script_fuzz.cpp
                     LIBS stickslip_hal_host stickslip_firmware_loop stickslip_test_support MAX_LEN 1024 RUNS 3000
                     SEEDS ${fuzz_seeds}/run_script)
stickslip_add_fuzzer(site SOURCE site_fuzz.cpp LIBS stickslip_site MAX_LEN 4096 RUNS 1000
                     SEEDS ${reference}/sites)
stickslip_add_fuzzer(stl SOURCE stl_fuzz.cpp LIBS stickslip_tool_common MAX_LEN 4096 RUNS 5000
                     SEEDS ${reference}/machines)
stickslip_add_fuzzer(asc SOURCE asc_fuzz.cpp LIBS stickslip_site MAX_LEN 2048 RUNS 5000)
stickslip_add_fuzzer(xyz SOURCE xyz_fuzz.cpp LIBS stickslip_site MAX_LEN 2048 RUNS 5000)
stickslip_add_fuzzer(machine SOURCE machine_fuzz.cpp LIBS stickslip_machine MAX_LEN 4096 RUNS 3000
                     SEEDS ${reference}/machines)
stickslip_add_fuzzer(scenario SOURCE scenario_fuzz.cpp LIBS stickslip_sim MAX_LEN 4096 RUNS 3000
                     SEEDS ${reference}/scenarios ${PROJECT_SOURCE_DIR}/host_tests/firmware/data
                           ${PROJECT_SOURCE_DIR}/host_tests/tools/sim/data)
# The operator link's receive path: COBS deframer, frame decoders, monitor.
stickslip_add_fuzzer(link SOURCE link_fuzz.cpp LIBS stickslip_core MAX_LEN 1024 RUNS 20000)
# The survey readers: LAS scans, LandXML surfaces and pipe networks, pipe CSV,
# seeded from the reference survey site's own files.
stickslip_add_fuzzer(las SOURCE las_fuzz.cpp LIBS stickslip_site MAX_LEN 8192 RUNS 5000
                     SEEDS ${reference}/sites/survey)
stickslip_add_fuzzer(landxml SOURCE landxml_fuzz.cpp LIBS stickslip_site MAX_LEN 16384 RUNS 2000
                     SEEDS ${reference}/sites/survey)
stickslip_add_fuzzer(pipe_csv SOURCE pipe_csv_fuzz.cpp LIBS stickslip_site MAX_LEN 2048 RUNS 5000
                     SEEDS ${reference}/sites/survey)
