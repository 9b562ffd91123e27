# stickslip-tables: build, inspect and embed table images; the map benchmark.
add_executable(stickslip-tables
  main.cpp
  bench_cmd.cpp
  build_cmd.cpp
  embed_cmd.cpp
  inspect_cmd.cpp
  slices.cpp
)
target_link_libraries(stickslip-tables PRIVATE stickslip_image_compose stickslip_site stickslip_machine stickslip_tool_common stickslip_warnings)

# stickslip_embed_tables_image() for the firmware build.
include(${CMAKE_CURRENT_SOURCE_DIR}/embed_tables_image.cmake)
