# The tools are built in Debug on purpose (sanitisers); only a few predicates are used.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE CACHE INTERNAL "")
find_package(CGAL REQUIRED)
find_package(assimp REQUIRED)
stickslip_add_gtest(site_test
  SOURCES edt_test.cpp obstacles_test.cpp site_load_test.cpp site_map_test.cpp
    self_intersecting_mesh_test.cpp data_bounds_test.cpp
    raster_test.cpp las_test.cpp design_surface_test.cpp pipe_test.cpp survey_mesh_test.cpp fine_bricks_test.cpp
  LIBS stickslip_site)
target_compile_definitions(site_test PRIVATE STICKSLIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The survey data tests write GeoTIFFs and CRSs through GDAL.
find_package(GDAL REQUIRED)
target_link_libraries(site_test PRIVATE GDAL::GDAL)
# Real mesh files: every format (assimp's exporter writes the scene
# formats), repair, and the map against CGAL's exact distances.
stickslip_add_gtest(site_mesh_test
  SOURCES mesh_import_test.cpp mesh_repair_test.cpp
  LIBS stickslip_site CGAL::CGAL assimp::assimp)
