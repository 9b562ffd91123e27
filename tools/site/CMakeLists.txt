# Site description -> exact obstacle geometry and the voxel distance map.
find_package(Threads REQUIRED)
add_library(stickslip_site STATIC
  edt.cpp
  geometry.cpp
  grid_files.cpp
  obstacles.cpp
  site_loader.cpp
  site_map.cpp
)
target_link_libraries(stickslip_site PUBLIC stickslip_tool_common Threads::Threads PRIVATE stickslip_warnings)
