# stickslip-tables: build, inspect and embed table images; the map benchmark.
add_executable(stickslip-tables
  main.cpp
  bench_cmd.cpp
  build_cmd.cpp
  embed_cmd.cpp
  inspect_cmd.cpp
  slices.cpp
)
target_link_libraries(stickslip-tables PRIVATE stickslip_site stickslip_machine stickslip_tool_common stickslip_warnings)
# The program sits in the build's tools/ folder: build/host/tools/stickslip-tables.
set_target_properties(stickslip-tables PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)

# stickslip_embed_tables_image() for the firmware build.
include(${CMAKE_CURRENT_SOURCE_DIR}/embed_tables_image.cmake)
