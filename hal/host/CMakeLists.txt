# The host backend: the simulated excavator behind the HAL facade.
add_library(stickslip_hal_host STATIC host_hal.cpp real_time_pacer.cpp udp_link.cpp)
target_link_libraries(stickslip_hal_host PUBLIC stickslip_hal_api stickslip_hal_common PRIVATE stickslip_warnings)
