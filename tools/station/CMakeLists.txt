# The operator station (docs/station.md): a Boost.Beast web server for the
# page (three.js from npm, tools/station/web), the link's command frames from
# the page's input, and the view's data from the table image, the site and
# the live simulator's telemetry.
add_library(stickslip_station STATIC
  machine_view.cpp
  operator_input.cpp
  replay.cpp
  site_gltf.cpp
  soil_view.cpp
  station.cpp
  station_data.cpp
  station_options.cpp
  telemetry_decode.cpp
  tlm_follow.cpp
  view_sample.cpp
  web_server.cpp
)
target_link_libraries(stickslip_station PUBLIC stickslip_link_tools stickslip_sim_output stickslip_site
                      PRIVATE stickslip_warnings)
target_compile_definitions(stickslip_station PRIVATE
                           STICKSLIP_STATION_WEB_DIR="${CMAKE_CURRENT_SOURCE_DIR}/web")

add_executable(stickslip-station station_main.cpp)
target_link_libraries(stickslip-station PRIVATE stickslip_station stickslip_warnings)
