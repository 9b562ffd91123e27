# The simulator's outputs after a run: the soil model, the dig metrics and
# the SVG pictures (docs/simulation.md). Included from tools/sim/CMakeLists.txt.
add_library(stickslip_sim_output STATIC
  ${CMAKE_CURRENT_LIST_DIR}/soil.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dig_metrics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pictures.cpp
  ${CMAKE_CURRENT_LIST_DIR}/picture_scene.cpp
  ${CMAKE_CURRENT_LIST_DIR}/picture_sections.cpp
  ${CMAKE_CURRENT_LIST_DIR}/side_view.cpp
  ${CMAKE_CURRENT_LIST_DIR}/plan_view.cpp
  ${CMAKE_CURRENT_LIST_DIR}/soil_profiles.cpp
  ${CMAKE_CURRENT_LIST_DIR}/svg.cpp
)
target_link_libraries(stickslip_sim_output PUBLIC stickslip_tool_common stickslip_site PRIVATE stickslip_warnings)
