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

add_subdirectory(reference)

# Synthetic tables shared by the kinematics, cycle and simulation tests.
add_library(stickslip_test_support STATIC support/test_tables.cpp)
target_include_directories(stickslip_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support ${PROJECT_SOURCE_DIR})
target_link_libraries(stickslip_test_support PUBLIC stickslip_tool_common PRIVATE stickslip_warnings)

add_subdirectory(core)

add_subdirectory(hal)
add_subdirectory(tools)
add_subdirectory(firmware)  # the firmware on the QEMU boards (label "target")
