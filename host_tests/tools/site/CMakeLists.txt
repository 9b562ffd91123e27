stickslip_add_gtest(site_test
  SOURCES edt_test.cpp obstacles_test.cpp site_load_test.cpp site_map_test.cpp
    self_intersecting_mesh_test.cpp data_bounds_test.cpp
    raster_test.cpp las_test.cpp design_surface_test.cpp pipe_test.cpp
  LIBS stickslip_site)
target_compile_definitions(site_test PRIVATE STICKSLIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The survey data tests write GeoTIFFs and CRSs through GDAL.
find_package(GDAL REQUIRED)
target_link_libraries(site_test PRIVATE GDAL::GDAL)
