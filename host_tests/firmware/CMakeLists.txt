# The firmware on the QEMU boards, tested from the host build (CTest label
# "target"). The host configure builds both board images as external
# projects of this same source tree (the board presets' settings), and a
# host program generates the tables and run scripts they are tested with;
# the tests reflash copies of the ELF (objcopy --update-section), run them in
# qemu-system-arm and check the UART.
include(ExternalProject)

add_executable(stickslip-fw-testdata fw_test_data.cpp)
target_link_libraries(stickslip-fw-testdata PRIVATE stickslip_tool_common stickslip_hal_common stickslip_warnings)

add_executable(stickslip-fw-host-tlm host_tlm.cpp)
target_link_libraries(stickslip-fw-host-tlm PRIVATE stickslip_hal_host stickslip_firmware_loop stickslip_tool_common
                      stickslip_warnings)

# The live link's proof: a test operator station on the board's link UART,
# and the host replay of what the board received (check_live_link.sh).
add_executable(stickslip-fw-live-station live_station.cpp)
target_link_libraries(stickslip-fw-live-station PRIVATE stickslip_core stickslip_tool_common stickslip_warnings)
add_executable(stickslip-fw-live-check live_replay_check.cpp)
target_link_libraries(stickslip-fw-live-check PRIVATE stickslip_hal_host stickslip_firmware_loop stickslip_tool_common
                      stickslip_warnings)

set(fw_data ${CMAKE_CURRENT_BINARY_DIR}/data)

# A board's telemetry for a scenario on the demo tables, bit-identical to the
# simulator's (compare_with_sim.sh): fw_<board>_<what>_bit_identical_to_simulator.
# Uses the caller's `board` and `fw`; an optional fourth argument names other
# tables of the test data (default demo.img).
# OUTCOMES: the filter outcomes the run must reach (compare_with_sim.sh).
function(fw_compare_with_sim what scenario work)
  cmake_parse_arguments(ARG "" "TABLES" "OUTCOMES" ${ARGN})
  set(tables demo.img)
  if(ARG_TABLES)
    set(tables ${ARG_TABLES})
  endif()
  list(JOIN ARG_OUTCOMES "," outcomes)
  add_test(NAME fw_${board}_${what}_bit_identical_to_simulator
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_with_sim.sh ${board} ${fw} ${fw_data}/${tables}
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/${scenario}.json ${fw_data}/demo.machine_id
                   $<TARGET_FILE:stickslip-sim> ${CMAKE_CURRENT_BINARY_DIR}/${work}-${board} "${outcomes}")
  set_tests_properties(fw_${board}_${what}_bit_identical_to_simulator PROPERTIES LABELS target TIMEOUT 180)
endfunction()
add_custom_command(OUTPUT ${fw_data}/demo.img ${fw_data}/demo.run ${fw_data}/paper.img ${fw_data}/demo_pipe.img
  COMMAND stickslip-fw-testdata ${fw_data} --paper
  DEPENDS stickslip-fw-testdata
  COMMENT "Firmware test data: tables and run scripts")
add_custom_target(stickslip_fw_test_data ALL DEPENDS ${fw_data}/demo.img ${fw_data}/demo.run ${fw_data}/paper.img)

# The run-time diagnostics on the host: the program-flow signature, and the
# periodic ROM test in the firmware's own loop on the host HAL.
stickslip_add_gtest(firmware_program_flow_test SOURCES program_flow_test.cpp LIBS stickslip_firmware_loop)
stickslip_add_gtest(firmware_loop_rom_test SOURCES loop_rom_test.cpp
                    LIBS stickslip_hal_host stickslip_firmware_loop stickslip_tool_common)
target_compile_definitions(firmware_loop_rom_test PRIVATE STICKSLIP_FW_DATA_DIR="${fw_data}")
add_dependencies(firmware_loop_rom_test stickslip_fw_test_data)
# The loop's reaction to each failing HAL call (hal/include/hal/hal.hpp), injected by the host HAL.
stickslip_add_gtest(firmware_hal_failure_test SOURCES hal_failure_test.cpp
                    LIBS stickslip_hal_host stickslip_firmware_loop stickslip_tool_common)
target_compile_definitions(firmware_hal_failure_test PRIVATE STICKSLIP_FW_DATA_DIR="${fw_data}")
add_dependencies(firmware_hal_failure_test stickslip_fw_test_data)
# A live run script on the host HAL: refused without a transport, else fed by it alone.
stickslip_add_gtest(firmware_live_source_test SOURCES live_source_test.cpp
                    LIBS stickslip_hal_host stickslip_firmware_loop stickslip_tool_common)
target_compile_definitions(firmware_live_source_test PRIVATE STICKSLIP_FW_DATA_DIR="${fw_data}")
add_dependencies(firmware_live_source_test stickslip_fw_test_data)

# stickslip-tables inspect gives the firmware's verdict on the same images
# (the QEMU tests below expect these words on the UART).
if(TARGET stickslip-tables)
  foreach(bad huge_boom:kinematics_out_of_range empty_link:link_without_spheres)
    string(REPLACE ":" ";" bad ${bad})
    list(GET bad 0 image)
    list(GET bad 1 reason)
    add_test(NAME tables_inspect_refuses_${image} COMMAND stickslip-tables inspect ${fw_data}/${image}.img)
    # The exit code (1) is not checked here: the verdict and the field's byte are.
    set_tests_properties(tables_inspect_refuses_${image} PROPERTIES
                         PASS_REGULAR_EXPRESSION "image refused \\([a-z_]+\\): ${reason}: .* \\(the field at byte [0-9]+\\)")
  endforeach()
endif()

# A second host tree (the clang one) need not build and run the boards again.
if(NOT STICKSLIP_BOARD_TESTS)
  return()
endif()

find_program(STICKSLIP_ARM_GXX arm-none-eabi-g++)
find_program(STICKSLIP_QEMU_ARM qemu-system-arm)
if(NOT STICKSLIP_ARM_GXX OR NOT STICKSLIP_QEMU_ARM)
  # Not silently skipped: a failing test says what is missing.
  message(WARNING "arm-none-eabi-g++ or qemu-system-arm not found: the firmware tests cannot run (tools/dev deps)")
  add_test(NAME firmware_toolchain_installed COMMAND ${CMAKE_COMMAND} -E false)
  set_tests_properties(firmware_toolchain_installed PROPERTIES LABELS target)
  return()
endif()

set(qemu_run bash ${CMAKE_CURRENT_SOURCE_DIR}/qemu_run.sh)
set(m3_flags -mcpu=cortex-m3 -mthumb -mfloat-abi=soft)

foreach(board mps2-an385 mps2-an500)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${board})
  set(fw ${dir}/firmware/board/stickslip-fw.elf)
  ExternalProject_Add(stickslip_fw_${board}
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${dir}
    # The board preset's settings, in the host's generator so that the
    # default build step shares the parent's make jobserver.
    CONFIGURE_COMMAND ${CMAKE_COMMAND} --preset ${board} -G ${CMAKE_GENERATOR} -S ${PROJECT_SOURCE_DIR} -B ${dir}
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON
    BUILD_BYPRODUCTS ${fw} ${dir}/firmware/board/stickslip-fault-probe.elf
                     ${dir}/firmware/board/stickslip-watchdog-probe.elf
                     ${dir}/firmware/board/stickslip-skip-checkpoint-probe.elf
                     ${dir}/firmware/board/stickslip-early-kick-probe.elf
                     ${dir}/firmware/board/stickslip-rom-flip-probe.elf)

  set(demo --tables ${fw_data}/demo.img --script ${fw_data}/demo.run)
  add_test(NAME fw_${board}_runs_demo
           COMMAND ${qemu_run} --board ${board} --elf ${fw} ${demo} --exit 0
                   --expect "stickslip firmware on ${board}: boot" --expect "tables ok: machine fw-test-demo"
                   --expect "RUN END cycles=365 " --reject "REJECTED" --reject "FAULT" --expect "overruns=0 "
                   --expect "rom test: 224832 bytes in slices of 2048" --reject "CORRUPTED")
  add_test(NAME fw_${board}_telemetry_bit_identical_to_host
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_tlm.sh ${board} ${fw} ${fw_data}/demo.img
                   ${fw_data}/demo.run ${CMAKE_CURRENT_BINARY_DIR}/compare-${board}
                   -- $<TARGET_FILE:stickslip-fw-host-tlm> ${fw_data}/demo.img ${fw_data}/demo.run)

  if(TARGET stickslip-sim)
    # The same against the simulator itself: it compiles the scenario (with
    # seeded operator error) into the run script the board embeds.
    fw_compare_with_sim(telemetry fw_demo_scenario sim-compare OUTCOMES slid safe_state)
    # Every error class of the operator link, played by the scripted station
    # into the board's decoder: the counters, the degraded link and the
    # timeout bit-identical to the simulator (host_tests/tools/sim/link_faults_test.cpp).
    fw_compare_with_sim(link_faults fw_link_faults_scenario link-faults OUTCOMES safe_state)
    # Fractional λ on: the approach band's slowing, bit-identical to the simulator.
    fw_compare_with_sim(approach_band fw_approach_band_scenario approach-band)
    # Warning zones on (a 21 cm band, k on one of the demo map's levels): the zones in telemetry, the warning
    # output's OUT lines (the board's LED register read back) and the
    # incursion log's INC lines bit-identical to the simulator, and the
    # LEDs written as QEMU's FPGA I/O model saw it.
    add_test(NAME fw_${board}_warning_zones_bit_identical_to_simulator
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_warning_zones.sh ${board} ${fw} ${fw_data}/demo.img
                     ${CMAKE_CURRENT_SOURCE_DIR}/data/fw_warning_zones_scenario.json ${fw_data}/demo.machine_id
                     $<TARGET_FILE:stickslip-sim> ${CMAKE_CURRENT_BINARY_DIR}/warning-zones-${board})
    set_tests_properties(fw_${board}_warning_zones_bit_identical_to_simulator PROPERTIES LABELS target TIMEOUT 300)
    # Curl in contact on, with a small work budget: curled slides and deferred
    # decisions, bit-identical to the simulator.
    fw_compare_with_sim(curl_in_contact fw_curl_in_contact_scenario curl-in-contact OUTCOMES slid deferred)
    # Every optional feature of the filter on at once, bit-identical to the simulator.
    fw_compare_with_sim(all_features fw_all_features_scenario all-features OUTCOMES slid deferred)
    # Self-collision on: the bucket pulled towards the body stops at k, bit-identical to the simulator.
    fw_compare_with_sim(self_collision fw_self_collision_scenario self-collision)
    # A buried pipe across the floor: the sliding bucket stops at k from it, bit-identical to the simulator.
    fw_compare_with_sim(utility fw_utility_scenario utility TABLES demo_pipe.img OUTCOMES stuck)
    # An injected stuck boom encoder (from cycle 50) latches sensor_fault on
    # the board, bit-identically to the simulator (docs/reliability.md).
    add_test(NAME fw_${board}_sensor_fault_latches_bit_identical_to_simulator
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_sensor_fault.sh 50 30 --
                     ${board} ${fw} ${fw_data}/demo.img ${CMAKE_CURRENT_SOURCE_DIR}/data/fw_sensor_fault_scenario.json
                     ${fw_data}/demo.machine_id $<TARGET_FILE:stickslip-sim> ${CMAKE_CURRENT_BINARY_DIR}/sensor-fault-${board})
    set_tests_properties(fw_${board}_sensor_fault_latches_bit_identical_to_simulator PROPERTIES LABELS target TIMEOUT 180)
    # The run script's k takes effect on the board: 0.5 m stops where 0.1 m does not.
    add_test(NAME fw_${board}_run_script_k_takes_effect
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_k_on_board.sh ${board} ${fw} ${fw_data}/demo.img
                     ${CMAKE_CURRENT_SOURCE_DIR}/data/fw_k_scenario.json ${fw_data}/demo.machine_id
                     $<TARGET_FILE:stickslip-sim> ${CMAKE_CURRENT_BINARY_DIR}/k-${board})
    set_tests_properties(fw_${board}_run_script_k_takes_effect PROPERTIES LABELS target TIMEOUT 300)
    # The live operator link on the board's UART1, replayed on the host bit for bit.
    add_test(NAME fw_${board}_live_link_bit_identical_to_host
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_live_link.sh ${board} ${fw} ${fw_data}/demo.img
                     ${CMAKE_CURRENT_SOURCE_DIR}/data/fw_live_scenario.json ${fw_data}/demo.machine_id
                     $<TARGET_FILE:stickslip-sim> $<TARGET_FILE:stickslip-fw-live-station>
                     $<TARGET_FILE:stickslip-fw-live-check> ${CMAKE_CURRENT_BINARY_DIR}/live-${board})
    set_tests_properties(fw_${board}_live_link_bit_identical_to_host PROPERTIES LABELS target TIMEOUT 300)
  endif()

  # Boot validation: each broken check keeps motion disabled and says why.
  set(refuse --exit 1 --expect "motion disabled" --expect "setpoint_writes=0 " --reject "tables ok")
  add_test(NAME fw_${board}_refuses_bad_magic
           COMMAND ${qemu_run} --board ${board} --elf ${fw} --tables ${fw_data}/bad_magic.img
                   --script ${fw_data}/demo.run ${refuse} --expect "TABLES REJECTED: bad magic")
  add_test(NAME fw_${board}_refuses_bad_version
           COMMAND ${qemu_run} --board ${board} --elf ${fw} --tables ${fw_data}/bad_version.img
                   --script ${fw_data}/demo.run ${refuse} --expect "TABLES REJECTED: unsupported format version")
  add_test(NAME fw_${board}_refuses_oversize_image
           COMMAND ${qemu_run} --board ${board} --elf ${fw} --tables ${fw_data}/oversize.img
                   --script ${fw_data}/demo.run ${refuse} --expect "TABLES REJECTED: truncated")
  add_test(NAME fw_${board}_refuses_crc_mismatch
           COMMAND ${qemu_run} --board ${board} --elf ${fw} --tables ${fw_data}/bad_crc.img
                   --script ${fw_data}/demo.run ${refuse} --expect "TABLES REJECTED: CRC-32 mismatch")
  add_test(NAME fw_${board}_refuses_a_2147_m_boom
           COMMAND ${qemu_run} --board ${board} --elf ${fw} --tables ${fw_data}/huge_boom.img
                   --script ${fw_data}/demo.run ${refuse} --expect "TABLES REJECTED: kinematics_out_of_range")
  add_test(NAME fw_${board}_refuses_a_link_without_spheres
           COMMAND ${qemu_run} --board ${board} --elf ${fw} --tables ${fw_data}/empty_link.img
                   --script ${fw_data}/demo.run ${refuse} --expect "TABLES REJECTED: link_without_spheres")
  add_test(NAME fw_${board}_refuses_other_machine
           COMMAND ${qemu_run} --board ${board} --elf ${fw} --tables ${fw_data}/demo.img
                   --script ${fw_data}/other_machine.run ${refuse}
                   --expect "TABLES REJECTED: machine identity mismatch")
  add_test(NAME fw_${board}_refuses_when_nothing_flashed
           COMMAND ${qemu_run} --board ${board} --elf ${fw} --exit 1
                   --expect "RUN SCRIPT REJECTED" --expect "TABLES REJECTED: bad magic" --reject "tables ok")

  # The paper-size image boots; a period the cycle cannot keep is an overrun.
  add_test(NAME fw_${board}_overrun_latches_fault
           COMMAND ${qemu_run} --board ${board} --elf ${fw} --tables ${fw_data}/paper.img
                   --script ${fw_data}/paper_overrun.run --exit 1 --expect "tables ok: machine fw-test-paper"
                   --expect "spheres 957" --reject "overruns=0 " --reject "FAULT")

  # Faults: latched, safe state commanded, reported, distinct exit codes.
  add_test(NAME fw_${board}_cpu_fault_commands_safe_state
           COMMAND ${qemu_run} --board ${board} --elf ${dir}/firmware/board/stickslip-fault-probe.elf
                   --script ${fw_data}/demo.run --exit 3 --expect "FAULT hard_fault: exception 6"
                   --expect "safe state commanded" --reject "still running")
  add_test(NAME fw_${board}_watchdog_commands_safe_state
           COMMAND ${qemu_run} --board ${board} --elf ${dir}/firmware/board/stickslip-watchdog-probe.elf
                   --script ${fw_data}/demo.run --exit 4 --expect "FAULT watchdog: exception 2"
                   --expect "safe state commanded" --reject "never fired")

  # Run-time diagnostics: the controller with one fault injected at link
  # time (firmware/board/*_probe.cpp). A skipped checkpoint withholds the
  # kick, so the watchdog ends the run; a second kick in one cycle is early.
  set(probes ${dir}/firmware/board)
  add_test(NAME fw_${board}_program_flow_skipped_checkpoint
           COMMAND ${qemu_run} --board ${board} --elf ${probes}/stickslip-skip-checkpoint-probe.elf ${demo} --exit 4
                   --expect "flow probe: checkpoint stepped skipped in cycle 30"
                   --expect "FAULT program_flow: cycle 30 passed 6 of 7 checkpoints"
                   --expect "FAULT watchdog: exception 2" --expect "safe state commanded" --reject "RUN END")
  add_test(NAME fw_${board}_watchdog_early_kick
           COMMAND ${qemu_run} --board ${board} --elf ${probes}/stickslip-early-kick-probe.elf ${demo} --exit 4
                   --expect "kick probe: an extra watchdog kick in cycle 30"
                   --expect "FAULT watchdog: early kick, a second one before period boundary 31"
                   --expect "safe state commanded" --reject "program_flow" --reject "RUN END")
  add_test(NAME fw_${board}_rom_test_detects_flipped_bit
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_rom_flip.sh ${board} ${probes}/stickslip-rom-flip-probe.elf
                   ${fw_data}/demo.img ${fw_data}/demo.run)

  add_test(NAME fw_${board}_heap_is_a_link_error
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_no_heap_link.sh ${dir})
  add_test(NAME fw_${board}_links_no_heap_routine
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh no-heap ${fw})
  add_test(NAME fw_${board}_slots_at_documented_addresses
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh slots ${fw})

  set(board_tests fw_${board}_runs_demo fw_${board}_telemetry_bit_identical_to_host fw_${board}_refuses_bad_magic
      fw_${board}_refuses_bad_version fw_${board}_refuses_oversize_image fw_${board}_refuses_crc_mismatch
      fw_${board}_refuses_a_2147_m_boom fw_${board}_refuses_a_link_without_spheres
      fw_${board}_refuses_other_machine fw_${board}_refuses_when_nothing_flashed fw_${board}_overrun_latches_fault
      fw_${board}_cpu_fault_commands_safe_state fw_${board}_watchdog_commands_safe_state
      fw_${board}_program_flow_skipped_checkpoint fw_${board}_watchdog_early_kick
      fw_${board}_rom_test_detects_flipped_bit
      fw_${board}_heap_is_a_link_error fw_${board}_links_no_heap_routine fw_${board}_slots_at_documented_addresses)
  set_tests_properties(${board_tests} PROPERTIES LABELS target TIMEOUT 180)
endforeach()
# The heap probes build in the board trees: never two at once in one tree.
set_tests_properties(fw_mps2-an385_heap_is_a_link_error PROPERTIES RESOURCE_LOCK fw_build_mps2-an385)
set_tests_properties(fw_mps2-an500_heap_is_a_link_error PROPERTIES RESOURCE_LOCK fw_build_mps2-an500)

# The link-time path into the slots (STICKSLIP_TABLE_IMAGE / STICKSLIP_RUN_SCRIPT)
# gives the same run as the host (one board: it is a build of its own).
add_test(NAME fw_mps2-an385_link_time_embedding
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_link_time_embedding.sh mps2-an385 ${PROJECT_SOURCE_DIR}
                 ${fw_data} ${CMAKE_CURRENT_BINARY_DIR}/embedded-mps2-an385 $<TARGET_FILE:stickslip-fw-host-tlm>)
set_tests_properties(fw_mps2-an385_link_time_embedding PROPERTIES LABELS target TIMEOUT 300)

add_test(NAME fw_mps2-an385_has_no_soft_float
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.sh no-soft-float
                 ${CMAKE_CURRENT_BINARY_DIR}/mps2-an385/firmware/board/stickslip-fw.elf ${m3_flags})
set_tests_properties(fw_mps2-an385_has_no_soft_float PROPERTIES LABELS target)
