# The operator link's campaigns on the simulated station: link loss at random
# phases, and the reference digs over a lossy link.
add_library(stickslip_link_campaign STATIC station_run.cpp loss_phases.cpp phase_report.cpp lossy_digs.cpp
            lossy_report.cpp)
target_link_libraries(stickslip_link_campaign PUBLIC stickslip_sim PRIVATE stickslip_warnings)

add_executable(stickslip-link-campaign link_campaign_main.cpp)
target_link_libraries(stickslip-link-campaign PRIVATE stickslip_link_campaign stickslip_warnings)
