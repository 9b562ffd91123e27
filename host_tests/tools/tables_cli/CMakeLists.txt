# The table image round trip (gtest) and stickslip-tables from the outside.
stickslip_add_gtest(tables_image_test
  SOURCES image_test.cpp ${PROJECT_SOURCE_DIR}/tools/tables_cli/slices.cpp
  LIBS stickslip_site)

foreach(case help usage_errors build_and_inspect failed_build_leaves_nothing inspect_rejects_corruption embed
             cmake_embed bench_site survey_bad_files_leave_nothing hostile_json mesh_files directory_for_a_file empty_link
             file_size_limit symlink_output)
  add_test(NAME tables_cli_${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${case} $<TARGET_FILE:stickslip-tables>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work $<TARGET_FILE:stickslip-sim>)
  set_tests_properties(tables_cli_${case} PROPERTIES LABELS "unit;cli" TIMEOUT 300)
endforeach()
stickslip_add_gtest(tables_sphere_order_test SOURCES sphere_order_test.cpp LIBS stickslip_test_support)
