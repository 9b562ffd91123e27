# The closed-loop campaign's dig runner (campaign.sh drives it on all cores).
add_library(stickslip_campaign STATIC dig.cpp)
target_link_libraries(stickslip_campaign PUBLIC stickslip_sim PRIVATE stickslip_warnings)

add_executable(stickslip-campaign campaign_main.cpp)
target_link_libraries(stickslip-campaign PRIVATE stickslip_campaign stickslip_warnings)
