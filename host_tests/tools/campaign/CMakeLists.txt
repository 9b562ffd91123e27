stickslip_add_gtest(campaign_dig_test SOURCES dig_test.cpp LIBS stickslip_campaign)
target_compile_definitions(campaign_dig_test PRIVATE STICKSLIP_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/tools/reference")

# The campaign on the reference tables (label campaign), optimised builds only,
# like the closed-loop digs whose tables it shares (host_tests/tools/sim).
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  set(tables ${CMAKE_BINARY_DIR}/reference)
  set(campaign ${PROJECT_SOURCE_DIR}/tools/campaign/campaign.sh)
  # campaign.sh and report.sh run these from ${CMAKE_BINARY_DIR}/bin.
  add_dependencies(stickslip_release_checks stickslip-tables stickslip-campaign)
  # What CI runs: a sample of 50 digs; fails on a stencil violation, a sticky
  # link below k, or a dig that failed to run.
  add_test(NAME campaign_sample_50
           COMMAND ${campaign} --build ${CMAKE_BINARY_DIR} --tables ${tables} --digs 50
                   --out ${CMAKE_BINARY_DIR}/campaign-sample)
  # Two shards (one through GNU parallel's ssh engine) give the same lines as
  # one run; a dig killed mid-write is redone and a finished one is not.
  add_test(NAME campaign_shards_match_one_run
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/shard_test.sh ${campaign} ${CMAKE_BINARY_DIR} ${tables}
                   ${CMAKE_BINARY_DIR}/campaign-shards)
  set_tests_properties(campaign_sample_50 campaign_shards_match_one_run PROPERTIES
                       FIXTURES_REQUIRED "tables_corner;tables_trench;tables_wave" LABELS campaign
                       RUN_SERIAL TRUE)
  add_dependencies(campaign_dig_test stickslip-campaign)
endif()
