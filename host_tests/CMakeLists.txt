# GoogleTest suites, mirroring the source folders.
find_package(GTest REQUIRED)
include(GoogleTest)

# stickslip_add_gtest(NAME sources... [LIBS libs...] [LABELS labels...])
function(stickslip_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main stickslip_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

# What CI's gcc release tree builds (tools/dev test) before it runs the tests
# labelled closed_loop and campaign: the programs those tests run. Each block
# that registers such a test adds them here, next to the test; the rest of the
# tree gets gcc's warnings from tools/ci/gcc_syntax_check.py, and
# tools/ci/release_programs_built.py fails when a test names a program this
# target did not build.
add_custom_target(stickslip_release_checks)

add_subdirectory(reference)

# Synthetic tables shared by the kinematics, cycle and simulation tests.
add_library(stickslip_test_support STATIC support/test_tables.cpp)
target_include_directories(stickslip_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support ${PROJECT_SOURCE_DIR})
target_link_libraries(stickslip_test_support PUBLIC stickslip_tool_common PRIVATE stickslip_warnings)

add_subdirectory(core)

add_subdirectory(hal)
add_subdirectory(tools)
add_subdirectory(firmware)  # the firmware on the QEMU boards (label "target")
