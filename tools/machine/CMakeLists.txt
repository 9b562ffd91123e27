# Machine description -> kinematics and the guaranteed-coverage sphere model.
add_library(stickslip_machine STATIC
  link_geometry.cpp
  triangle_clip.cpp
  accuracy_regions.cpp
  cell_tree.cpp
  coverage_checks.cpp
  greedy_cover.cpp
  sphere_cover.cpp
  machine_model.cpp
)
target_link_libraries(stickslip_machine PUBLIC stickslip_tool_common PRIVATE stickslip_warnings)
find_package(Threads REQUIRED)
target_link_libraries(stickslip_machine PUBLIC Threads::Threads)
# The generator does millions of geometric tests; keep it optimised even in
# the debug (sanitizer) build so the test suite stays quick.
target_compile_options(stickslip_machine PRIVATE -O2)
