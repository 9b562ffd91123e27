# The method itself: integer-only, allocation-free, hardware-free.
add_library(stickslip_core STATIC
  clearance/clearance.cpp
  clearance/cluster_bounds.cpp
  clearance/evaluator.cpp
  clearance/self_clearance.cpp
  clearance/utility_clearance.cpp
  cycle/telemetry_codec.cpp
  cycle/incursion_log.cpp
  cycle/warning_zones.cpp
  filter/approach_band.cpp
  filter/contact_voxels.cpp
  filter/filter.cpp
  filter/slippery_mask.cpp
  filter/tangent_slide.cpp
  fixed/angle.cpp
  kinematics/excavator_kinematics.cpp
  link/cobs.cpp
  link/link_frame.cpp
  link/link_monitor.cpp
  link/operator_link.cpp
  cycle/controller.cpp
  cycle/controller_config.cpp
  cycle/cycle_types.cpp
  cycle/motion.cpp
  cycle/work_budget.cpp
  cycle/safe_state.cpp
  cycle/sensor_plausibility.cpp
  cycle/step_telemetry.cpp
  map/voxel_map.cpp
  tables/brick_section.cpp
  tables/image_scrub.cpp
  tables/tables_view.cpp
  tables/utility_section.cpp
)
# Include paths begin with the folder: "core/...".
target_include_directories(stickslip_core PUBLIC ${PROJECT_SOURCE_DIR})
# The rules are PRIVATE: host tools include core headers and may throw.
target_link_libraries(stickslip_core PRIVATE stickslip_warnings stickslip_embedded_rules)

# core/ must build for a Cortex-M3 without an FPU and pull in no soft-float
# or heap routine. The script cross-compiles it and checks with nm.
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME core_builds_for_cortex_m3_without_float_or_heap
           COMMAND bash ${PROJECT_SOURCE_DIR}/tools/ci/check_core_cortex_m3.sh
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cortex_m3_check)
  set_tests_properties(core_builds_for_cortex_m3_without_float_or_heap PROPERTIES LABELS "unit;target")
endif()
