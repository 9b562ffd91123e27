# tools/machine: machine descriptions and the guaranteed-coverage sphere model.
stickslip_add_gtest(tools_machine_test
  SOURCES machine_test.cpp cover_test.cpp region_test.cpp
  LIBS stickslip_machine)
target_compile_definitions(tools_machine_test PRIVATE STICKSLIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
