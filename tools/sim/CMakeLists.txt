# The host simulation: scenario compiler, runner (the firmware's own loop
# against the host HAL), and the stickslip-sim program.
include(${CMAKE_CURRENT_SOURCE_DIR}/output.cmake)

add_library(stickslip_sim STATIC scenario.cpp runner.cpp run_report.cpp site_outputs.cpp shape_metrics.cpp
                              motion_metrics.cpp simulated_station.cpp)
target_link_libraries(stickslip_sim PUBLIC stickslip_tool_common stickslip_hal_host stickslip_firmware_loop
                      stickslip_sim_output PRIVATE stickslip_warnings)

add_executable(stickslip-sim sim_main.cpp telemetry_sender.cpp)
target_link_libraries(stickslip-sim PRIVATE stickslip_sim stickslip_warnings)
