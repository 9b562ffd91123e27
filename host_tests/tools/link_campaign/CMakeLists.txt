stickslip_add_gtest(link_measure_test SOURCES link_measure_test.cpp LIBS stickslip_link_campaign)

# The link campaigns on the reference corner tables (label campaign), optimised
# builds only, like the dig campaign's sample whose tables it shares
# (host_tests/tools/sim). What CI runs: 50 loss phases, and one corner dig at
# 0, 30 and 70 % loss (70 % makes the operator acknowledge timeouts). Each
# exits 1 when a check fails.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  set(tables ${CMAKE_BINARY_DIR}/reference)
  set(ref ${PROJECT_SOURCE_DIR}/tools/reference)
  add_dependencies(stickslip_release_checks stickslip-link-campaign)
  add_test(NAME link_campaign_loss_phases_50
           COMMAND $<TARGET_FILE:stickslip-link-campaign> loss-phases --tables ${tables}/paper-corner.img
                   --scenario ${ref}/scenarios/paper-corner.json --runs 50 --out ${CMAKE_BINARY_DIR}/link-sample)
  add_test(NAME link_campaign_lossy_corner
           COMMAND $<TARGET_FILE:stickslip-link-campaign> lossy --reference ${ref} --tables-dir ${tables}
                   --stencils corner --seeds 1 --rates-percent 0,30,70 --out ${CMAKE_BINARY_DIR}/link-sample)
  set_tests_properties(link_campaign_loss_phases_50 link_campaign_lossy_corner PROPERTIES
                       FIXTURES_REQUIRED tables_corner LABELS campaign)
endif()
