# The operator station: its pieces in one process (unit), and the page in a
# real browser (label "browser"): headless Chromium from Debian, driven by
# puppeteer-core over the DevTools protocol, against the live simulator.
# Each runs alone (RUN_SERIAL): software WebGL takes a core, and the real-time
# tests beside it (these and the link's live_sim_test) would overrun their cycles.
stickslip_add_gtest(station_test SOURCES station_test.cpp LIBS stickslip_station)
stickslip_add_gtest(station_tlm_follow_test SOURCES tlm_follow_test.cpp LIBS stickslip_station)

find_program(STICKSLIP_NODE node)
find_program(STICKSLIP_CHROMIUM NAMES chromium chromium-browser)
if(NOT STICKSLIP_NODE OR NOT STICKSLIP_CHROMIUM)
  message(STATUS "station browser tests skipped: node or chromium not found (tools/dev deps installs them)")
  return()
endif()
set(web ${PROJECT_SOURCE_DIR}/tools/station/web)
set(fw_data ${CMAKE_BINARY_DIR}/host_tests/firmware/data)
set(out ${CMAKE_CURRENT_BINARY_DIR}/out)

add_test(NAME station_browser_live
         COMMAND ${STICKSLIP_NODE} ${web}/test/live.test.mjs $<TARGET_FILE:stickslip-sim> $<TARGET_FILE:stickslip-station>
                 ${fw_data}/demo.img ${fw_data}/demo.machine_id ${CMAKE_CURRENT_SOURCE_DIR}/data/station_live_scenario.json
                 ${out}/live)
set_tests_properties(station_browser_live PROPERTIES LABELS browser TIMEOUT 600 RUN_SERIAL TRUE
                     ENVIRONMENT CHROMIUM=${STICKSLIP_CHROMIUM})

# The same, driven by a gamepad: a fake one (the Gamepad API's navigator.getGamepads) made before the page loads.
add_test(NAME station_browser_gamepad
         COMMAND ${STICKSLIP_NODE} ${web}/test/gamepad.test.mjs $<TARGET_FILE:stickslip-sim> $<TARGET_FILE:stickslip-station>
                 ${fw_data}/demo.img ${fw_data}/demo.machine_id ${CMAKE_CURRENT_SOURCE_DIR}/data/station_live_scenario.json
                 ${out}/gamepad)
set_tests_properties(station_browser_gamepad PROPERTIES LABELS browser TIMEOUT 600 RUN_SERIAL TRUE
                     ENVIRONMENT CHROMIUM=${STICKSLIP_CHROMIUM})

# The station against a board in QEMU (label "target"): the board's link
# UART on TCP, its console in a file the station follows for the telemetry,
# driven from the page. The firmware is the one host_tests/firmware builds.
find_program(STICKSLIP_QEMU_ARM qemu-system-arm)
find_program(STICKSLIP_ARM_OBJCOPY arm-none-eabi-objcopy)
if(STICKSLIP_BOARD_TESTS AND STICKSLIP_QEMU_ARM AND STICKSLIP_ARM_OBJCOPY)
  set(board mps2-an385)
  add_test(NAME station_browser_${board}_live
           COMMAND ${STICKSLIP_NODE} ${web}/test/board.test.mjs ${board}
                   ${CMAKE_BINARY_DIR}/host_tests/firmware/${board}/firmware/board/stickslip-fw.elf ${fw_data}/demo.img
                   ${fw_data}/demo.machine_id ${CMAKE_CURRENT_SOURCE_DIR}/data/station_board_scenario.json
                   $<TARGET_FILE:stickslip-sim> $<TARGET_FILE:stickslip-station> ${out}/board-${board})
  # Disabled for now: it passed once on a loaded shared machine, then the
  # board's watchdog ended every run at boot (QEMU off the CPU for 8 periods).
  set_tests_properties(station_browser_${board}_live PROPERTIES LABELS "target;browser" TIMEOUT 900 RUN_SERIAL TRUE
                       DISABLED TRUE ENVIRONMENT CHROMIUM=${STICKSLIP_CHROMIUM})
endif()

# A replay of a short recorded run: the firmware demo scenario, run (not live) first.
set(demo_scenario ${PROJECT_SOURCE_DIR}/host_tests/firmware/data/fw_demo_scenario.json)
add_test(NAME station_demo_recording
         COMMAND sh -c "exec \"$0\" run --tables ${fw_data}/demo.img --machine-id \"$(cat ${fw_data}/demo.machine_id)\" \
                 --scenario ${demo_scenario} --out ${out}/demo-run --quiet" $<TARGET_FILE:stickslip-sim>)
set_tests_properties(station_demo_recording PROPERTIES LABELS browser FIXTURES_SETUP station_demo_recording)
add_test(NAME station_browser_replay_demo
         COMMAND ${STICKSLIP_NODE} ${web}/test/replay.test.mjs $<TARGET_FILE:stickslip-station> ${fw_data}/demo.img
                 ${out}/demo-run/log.csv ${out}/replay-demo)
set_tests_properties(station_browser_replay_demo PROPERTIES LABELS browser TIMEOUT 600 RUN_SERIAL TRUE
                     FIXTURES_REQUIRED station_demo_recording ENVIRONMENT CHROMIUM=${STICKSLIP_CHROMIUM})

# A telemetry stream with the warning zones on (TLM, OUT and INC lines, as a
# board prints them): the replay lists the incursion log.
set(zones_scenario ${PROJECT_SOURCE_DIR}/host_tests/firmware/data/fw_warning_zones_scenario.json)
add_test(NAME station_zones_recording
         COMMAND sh -c "mkdir -p ${out}/zones-run && exec \"$0\" run --tables ${fw_data}/demo.img \
                 --machine-id \"$(cat ${fw_data}/demo.machine_id)\" --scenario ${zones_scenario} \
                 --tlm ${out}/zones-run/run.tlm --quiet" $<TARGET_FILE:stickslip-sim>)
set_tests_properties(station_zones_recording PROPERTIES LABELS browser FIXTURES_SETUP station_zones_recording)
add_test(NAME station_browser_replay_zones
         COMMAND ${STICKSLIP_NODE} ${web}/test/replay.test.mjs $<TARGET_FILE:stickslip-station> ${fw_data}/demo.img
                 ${out}/zones-run/run.tlm ${out}/replay-zones)
set_tests_properties(station_browser_replay_zones PROPERTIES LABELS browser TIMEOUT 600 RUN_SERIAL TRUE
                     FIXTURES_REQUIRED station_zones_recording ENVIRONMENT CHROMIUM=${STICKSLIP_CHROMIUM})

# The corner dig of the paper on the reference tables, replayed with its site
# (obstacles, stencil, soil): optimised builds only, like the dig itself
# (host_tests/tools/sim: the tables take minutes under the sanitizers).
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  set(ref ${PROJECT_SOURCE_DIR}/tools/reference)
  set(image ${CMAKE_BINARY_DIR}/reference/paper-corner.img)
  add_dependencies(stickslip_release_checks stickslip-sim stickslip-station)
  add_test(NAME station_corner_recording
           COMMAND $<TARGET_FILE:stickslip-sim> run --tables ${image} --scenario ${ref}/scenarios/paper-corner.json
                   --machine ${ref}/machines/excavator-20t.json --out ${out}/corner-run --quiet)
  set_tests_properties(station_corner_recording PROPERTIES FIXTURES_REQUIRED tables_corner
                       FIXTURES_SETUP station_corner_recording LABELS "closed_loop;browser")
  add_test(NAME station_browser_replay_corner
           COMMAND ${STICKSLIP_NODE} ${web}/test/replay.test.mjs $<TARGET_FILE:stickslip-station> ${image}
                   ${out}/corner-run/log.csv ${ref}/sites/paper-corner.json ${out}/replay-corner)
  set_tests_properties(station_browser_replay_corner PROPERTIES LABELS "closed_loop;browser" TIMEOUT 600 RUN_SERIAL TRUE
                       FIXTURES_REQUIRED "tables_corner;station_corner_recording"
                       ENVIRONMENT CHROMIUM=${STICKSLIP_CHROMIUM})
endif()
