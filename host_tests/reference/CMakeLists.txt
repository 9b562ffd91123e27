# Double-precision reference of method §2-3 and analytic test scenes, for
# host tests only (never linked into core/ or the firmware).
add_library(stickslip_reference STATIC analytic_scene.cpp reference_filter.cpp)
target_include_directories(stickslip_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stickslip_reference PUBLIC stickslip_core PRIVATE stickslip_warnings)
