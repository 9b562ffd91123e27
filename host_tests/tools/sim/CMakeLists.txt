# The simulator's outputs: soil model, dig metrics, SVG pictures.
if(NOT TARGET stickslip_sim_output)
  # Until tools/sim/CMakeLists.txt includes it.
  include(${PROJECT_SOURCE_DIR}/tools/sim/output.cmake)
endif()
stickslip_add_gtest(sim_output_test
  SOURCES soil_test.cpp dig_metrics_test.cpp pictures_test.cpp
  LIBS stickslip_sim_output)
