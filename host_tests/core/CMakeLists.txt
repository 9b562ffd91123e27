# Core engine tests, mirroring core/. Each binary stays fast under
# the debug ASan/UBSan build: the whole set runs in well under a minute.
stickslip_add_gtest(core_smoke_test SOURCES smoke_test.cpp LIBS stickslip_core)

stickslip_add_gtest(core_fixed_test
  SOURCES fixed/fixed_math_test.cpp fixed/angle_test.cpp fixed/rotation_test.cpp
  LIBS stickslip_core)

stickslip_add_gtest(core_map_test SOURCES map/voxel_map_test.cpp map/brick_map_test.cpp LIBS stickslip_core)

stickslip_add_gtest(core_clearance_test
  SOURCES clearance/clearance_test.cpp clearance/tightness_test.cpp clearance/cluster_test.cpp clearance/fast_path_test.cpp
          clearance/memo_test.cpp clearance/evaluator_test.cpp clearance/narrow_forms.cpp
  LIBS stickslip_core stickslip_reference)

# Self-collision: sphere pairs against exact geometry, a joint sweep against double precision.
stickslip_add_gtest(core_self_clearance_test SOURCES clearance/self_clearance_test.cpp
                    LIBS stickslip_core stickslip_test_support)
# Buried utilities: sphere against capsule in long double, a joint sweep among pipes.
stickslip_add_gtest(core_utility_clearance_test SOURCES clearance/utility_clearance_test.cpp
                    LIBS stickslip_core stickslip_test_support)

stickslip_add_gtest(core_filter_test
  SOURCES filter/sticky_test.cpp filter/slippery_test.cpp filter/slippery_mask_test.cpp filter/filter_test.cpp
          filter/reference_comparison_test.cpp filter/cluster_filter_test.cpp filter/tangent_slide_test.cpp
          filter/approach_band_test.cpp filter/work_budget_test.cpp filter/curl_in_contact_test.cpp
          filter/utility_sticky_test.cpp filter/contact_voxels_test.cpp
  LIBS stickslip_core stickslip_reference)

stickslip_add_gtest(core_tables_test SOURCES tables/tables_view_test.cpp tables/image_scrub_test.cpp tables/brick_section_test.cpp LIBS stickslip_core stickslip_tool_common)

stickslip_add_gtest(core_cycle_test SOURCES cycle/telemetry_codec_test.cpp cycle/sensor_plausibility_test.cpp
                    LIBS stickslip_core)
stickslip_add_gtest(core_zones_test SOURCES cycle/warning_zones_test.cpp cycle/incursion_log_test.cpp
                    LIBS stickslip_core stickslip_reference)

# The operator link's safety layer: CRC, frames, monitor, COBS.
stickslip_add_gtest(core_link_test
  SOURCES link/safety_crc_test.cpp link/link_frame_test.cpp link/link_monitor_test.cpp link/cobs_test.cpp
  LIBS stickslip_core)

stickslip_add_gtest(kinematics_test SOURCES kinematics/kinematics_test.cpp kinematics/joint_range_test.cpp LIBS stickslip_core stickslip_test_support)
stickslip_add_gtest(controller_test SOURCES cycle/controller_test.cpp LIBS stickslip_core stickslip_test_support)
