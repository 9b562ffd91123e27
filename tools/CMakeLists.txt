# Host programs: table generation, the simulator front end, benchmarks.
find_package(nlohmann_json 3 REQUIRED)

# All host programs land in <build>/bin, where tools/dev and scripts find them.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Shared by every host tool: errors, atomic output, strict JSON, meshes and
# the one rotation type.
add_library(stickslip_tool_common STATIC
  common/atomic_file.cpp
  common/brick_data.cpp
  common/incursion_line.cpp
  common/json_reader.cpp
  common/mesh_geometry.cpp
  common/mesh_query.cpp
  common/mesh_stl_io.cpp
  common/mesh_winding.cpp
  common/rotation.cpp
  common/synthetic_excavator.cpp
  tables/image_writer.cpp
  tables/sphere_order.cpp
)
target_include_directories(stickslip_tool_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stickslip_tool_common PUBLIC stickslip_core nlohmann_json::nlohmann_json PRIVATE stickslip_warnings)
add_subdirectory(sim)
add_subdirectory(campaign)
add_subdirectory(link_campaign)
add_subdirectory(site)
add_subdirectory(tables_cli)
add_subdirectory(machine)
add_subdirectory(link)
add_subdirectory(station)
# Site map + machine -> image contents: one function for the CLI and the benchmarks.
add_library(stickslip_image_compose STATIC tables/compose_image.cpp)
target_link_libraries(stickslip_image_compose PUBLIC stickslip_site stickslip_machine stickslip_tool_common
                      PRIVATE stickslip_warnings)

add_subdirectory(bench)
