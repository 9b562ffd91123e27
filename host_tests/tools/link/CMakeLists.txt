# The operator link's host tools: the fault injector, inputs and transports
# in one process; the two programs' command lines and a loopback run of
# operator -> proxy -> fake controller as child processes.
stickslip_add_gtest(link_tools_test
  SOURCES fault_injector_test.cpp link_inputs_test.cpp frame_link_test.cpp
  LIBS stickslip_link_tools)

stickslip_add_gtest(link_tools_cli_test
  SOURCES link_cli_test.cpp link_end_to_end_test.cpp child_process.cpp fake_controller.cpp
  LIBS stickslip_link_tools)
target_compile_definitions(link_tools_cli_test PRIVATE STICKSLIP_OPERATOR_BIN="$<TARGET_FILE:stickslip-operator>"
                                                       STICKSLIP_LINK_PROXY_BIN="$<TARGET_FILE:stickslip-link-proxy>")
add_dependencies(link_tools_cli_test stickslip-operator stickslip-link-proxy)

# The live simulator through the proxy, in real time on loopback.
stickslip_add_gtest(live_sim_test SOURCES live_sim_test.cpp child_process.cpp LIBS stickslip_link_tools)
target_compile_definitions(live_sim_test PRIVATE
  STICKSLIP_OPERATOR_BIN="$<TARGET_FILE:stickslip-operator>"
  STICKSLIP_LINK_PROXY_BIN="$<TARGET_FILE:stickslip-link-proxy>"
  STICKSLIP_SIM_BIN="$<TARGET_FILE:stickslip-sim>"
  STICKSLIP_FW_DATA_DIR="${CMAKE_BINARY_DIR}/host_tests/firmware/data"
  STICKSLIP_FW_SCENARIO="${PROJECT_SOURCE_DIR}/host_tests/firmware/data/fw_demo_scenario.json")
add_dependencies(live_sim_test stickslip-operator stickslip-link-proxy stickslip-sim stickslip_fw_test_data)
