# The controller program: the cycle loop (shared by the boards and the host
# simulator), startup and fault handling (boards).
add_library(stickslip_firmware_loop STATIC controller_loop.cpp cycle_output.cpp diagnostics.cpp operator_frames.cpp
                                            program_flow.cpp zone_output.cpp)
target_include_directories(stickslip_firmware_loop PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stickslip_firmware_loop PUBLIC stickslip_hal_api stickslip_core
                      PRIVATE stickslip_warnings stickslip_embedded_rules)
