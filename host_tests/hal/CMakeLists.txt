stickslip_add_gtest(hal_common_test SOURCES run_script_test.cpp LIBS stickslip_hal_common)
stickslip_add_gtest(k_precedence_test SOURCES k_precedence_test.cpp LIBS stickslip_sim stickslip_test_support)
stickslip_add_gtest(plant_fault_test SOURCES plant_fault_test.cpp LIBS stickslip_hal_common)
stickslip_add_gtest(config_fault_test SOURCES config_fault_test.cpp LIBS stickslip_sim stickslip_test_support)
stickslip_add_gtest(tables_fault_test SOURCES tables_fault_test.cpp LIBS stickslip_sim stickslip_test_support)
# The boards' reception of the live operator link: pure logic, no registers.
stickslip_add_gtest(hal_mps2_link_stream_test SOURCES mps2/link_stream_test.cpp LIBS stickslip_core)
