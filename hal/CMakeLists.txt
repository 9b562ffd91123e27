# The hardware boundary: hal/include declares, one backend per platform defines.
# stickslip_hal_api: the facade alone ("hal/hal.hpp"), for the backends that
# define it and the firmware that calls it.
add_library(stickslip_hal_api INTERFACE)
target_include_directories(stickslip_hal_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stickslip_hal_api INTERFACE stickslip_core)

# hal/common: integer code both backends share (plant model, run script).
add_library(stickslip_hal_common STATIC
  common/plant_model.cpp
  common/run_script.cpp
  common/scripted_operator.cpp
  common/zone_lines.cpp
  common/simulated_machine.cpp
)
target_include_directories(stickslip_hal_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stickslip_hal_common PUBLIC stickslip_core PRIVATE stickslip_warnings stickslip_embedded_rules)

if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(host)
endif()
