# The simulator's outputs: soil model, dig metrics, SVG pictures.
if(NOT TARGET stickslip_sim_output)
  # Until tools/sim/CMakeLists.txt includes it.
  include(${PROJECT_SOURCE_DIR}/tools/sim/output.cmake)
endif()
stickslip_add_gtest(sim_output_test
  SOURCES soil_test.cpp dig_metrics_test.cpp pictures_test.cpp
  LIBS stickslip_sim_output)

# The closed loop: the firmware's loop against the simulated plant, the
# simulator's command line, and the paper's digs on the reference tables.
# A GoogleTest of the simulator library that reads the scenarios in data/.
function(sim_data_gtest name source)
  stickslip_add_gtest(${name} SOURCES ${source} LIBS stickslip_sim stickslip_test_support)
  target_compile_definitions(${name} PRIVATE STICKSLIP_SIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
endfunction()
sim_data_gtest(closed_loop_test closed_loop_test.cpp)
sim_data_gtest(sensor_fault_test sensor_fault_test.cpp)
stickslip_add_gtest(link_faults_test SOURCES link_faults_test.cpp LIBS stickslip_sim stickslip_test_support)
target_compile_definitions(link_faults_test
                           PRIVATE STICKSLIP_FW_DATA_SOURCE="${PROJECT_SOURCE_DIR}/host_tests/firmware/data"
                                   STICKSLIP_SIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
sim_data_gtest(approach_band_closed_loop_test approach_band_closed_loop_test.cpp)
sim_data_gtest(warning_zones_closed_loop_test warning_zones_closed_loop_test.cpp)
sim_data_gtest(curl_in_contact_closed_loop_test curl_in_contact_closed_loop_test.cpp)
sim_data_gtest(self_collision_closed_loop_test self_collision_closed_loop_test.cpp)
sim_data_gtest(utility_closed_loop_test utility_closed_loop_test.cpp)
stickslip_add_gtest(simulated_station_test SOURCES simulated_station_test.cpp LIBS stickslip_sim)
stickslip_add_gtest(sim_cli_test SOURCES sim_cli_test.cpp LIBS stickslip_test_support)
target_compile_definitions(sim_cli_test PRIVATE STICKSLIP_SIM_BIN="$<TARGET_FILE:stickslip-sim>")
add_dependencies(sim_cli_test stickslip-sim)

# The paper's experiment on the shipped reference tables, measured (docs/simulation.md).
# Registered in optimised builds only: generating the 20-t machine's sphere
# model under the sanitizers takes minutes. tools/dev test runs them from the
# host-release tree (label closed_loop; the seed sweeps also carry "long").
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  set(ref ${PROJECT_SOURCE_DIR}/tools/reference)
  set(machine ${ref}/machines/excavator-20t.json)
  set(out ${CMAKE_BINARY_DIR}/reference)
  file(MAKE_DIRECTORY ${out})
  add_dependencies(stickslip_release_checks stickslip-tables stickslip-sim)
  foreach(stencil corner trench wave)
    set(site ${ref}/sites/paper-${stencil}.json)
    set(scenario ${ref}/scenarios/paper-${stencil}.json)
    set(image ${out}/paper-${stencil}.img)
    add_test(NAME reference_tables_${stencil}
             COMMAND $<TARGET_FILE:stickslip-tables> build --site ${site} --machine ${machine} -o ${image})
    set_tests_properties(reference_tables_${stencil} PROPERTIES FIXTURES_SETUP tables_${stencil} LABELS closed_loop)
    # With its 2.5 cm bricks the reference image still fits the boards' 2 MiB table slot.
    add_test(NAME reference_tables_${stencil}_fit_the_board_slot
             COMMAND ${CMAKE_COMMAND} -DIMAGE=${image} -DSLOT_BYTES=2097152
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/image_fits_slot.cmake)
    set_tests_properties(reference_tables_${stencil}_fit_the_board_slot
                         PROPERTIES FIXTURES_REQUIRED tables_${stencil} LABELS closed_loop)
    set(check --check)
    add_test(NAME closed_loop_${stencil}
             COMMAND $<TARGET_FILE:stickslip-sim> run --tables ${image} --scenario ${scenario} --machine ${machine}
                     --site ${site} --out ${out}/run-${stencil} ${check})
    set_tests_properties(closed_loop_${stencil} PROPERTIES FIXTURES_REQUIRED tables_${stencil} LABELS closed_loop)
    add_test(NAME sweep_${stencil}
             COMMAND $<TARGET_FILE:stickslip-sim> sweep --tables ${image} --scenario ${scenario} --machine ${machine}
                     --site ${site} --seeds 12 --direction-deg 30 --magnitude 0.5 --out ${out}/sweep-${stencil} ${check})
    set_tests_properties(sweep_${stencil} PROPERTIES FIXTURES_REQUIRED tables_${stencil} LABELS "closed_loop;long")
  endforeach()
  # Self-collision (docs/self-collision.md): the bucket pulled in and down towards the cab on the
  # corner site stops at k from the machine's own body. Not --check: it digs nothing.
  add_test(NAME closed_loop_self_collision
           COMMAND $<TARGET_FILE:stickslip-sim> run --tables ${out}/paper-corner.img
                   --scenario ${ref}/scenarios/self-collision.json --machine ${machine}
                   --site ${ref}/sites/paper-corner.json --out ${out}/run-self-collision)
  set_tests_properties(closed_loop_self_collision PROPERTIES FIXTURES_REQUIRED tables_corner LABELS closed_loop
                       PASS_REGULAR_EXPRESSION "sticky links >= k: yes.*self-collision pairs >= k: yes.*stuck=")
  # Curl in slippery contact: the corner strategy with a fill curl at the
  # end of each floor pass digs the stencil as the plain corner does, and
  # nothing beyond it (the pass expression and --check decide).
  add_test(NAME closed_loop_corner_fill
           COMMAND $<TARGET_FILE:stickslip-sim> run --tables ${out}/paper-corner.img
                   --scenario ${ref}/scenarios/paper-corner-fill.json --machine ${machine}
                   --site ${ref}/sites/paper-corner.json --out ${out}/run-corner-fill --check)
  set_tests_properties(closed_loop_corner_fill PROPERTIES FIXTURES_REQUIRED tables_corner LABELS closed_loop
                       PASS_REGULAR_EXPRESSION "sticky links >= k: yes.*dug beyond the stencil: 0.00 L")
  # Why the tangent slide exists: with the paper's axis-aligned Λ alone the
  # wave's rising flanks stall the bucket (both "in" and "down" point into the
  # slope) and the dig stalls short of the scenario's minimum, while nothing
  # unsafe happens. (The pass expression decides; the exit code is 1.)
  add_test(NAME closed_loop_wave_paper_rule_stalls
           COMMAND $<TARGET_FILE:stickslip-sim> run --tables ${out}/paper-wave.img
                   --scenario ${ref}/scenarios/paper-wave.json --machine ${machine}
                   --site ${ref}/sites/paper-wave.json --out ${out}/run-wave-paper --slide paper --check)
  set_tests_properties(closed_loop_wave_paper_rule_stalls PROPERTIES FIXTURES_REQUIRED tables_wave LABELS closed_loop
                       PASS_REGULAR_EXPRESSION "sticky links >= k: yes.*dug beyond the stencil: 0.00 L.*NO, the dig stalled")
endif()
