# Site description -> exact obstacle geometry and the voxel distance map.
find_package(Threads REQUIRED)
# Mesh files of every common format (mesh_import.cpp), and CGAL's exact
# predicates for the repair (mesh_collinear.cpp).
find_package(assimp REQUIRED)
# The tools are built in Debug on purpose (sanitisers); only a few predicates are used.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE CACHE INTERNAL "")
find_package(CGAL REQUIRED)
add_library(stickslip_site STATIC
  box_cylinder_obstacles.cpp
  edt.cpp
  fine_bricks.cpp
  geometry.cpp
  grid_files.cpp
  height_grid.cpp
  map_layout.cpp
  heightfield_obstacle.cpp
  mesh_collinear.cpp
  mesh_holes.cpp
  mesh_import.cpp
  mesh_obstacle.cpp
  mesh_repair.cpp
  point_cloud_obstacle.cpp
  pose.cpp
  site.cpp
  site_loader.cpp
  site_map.cpp
  slab_stencils.cpp
  wave_stencil.cpp
  # Survey data: the site frame, rasters (GDAL), LAS, LandXML (pugixml), pipes
  design_surface.cpp
  landxml_files.cpp
  las_files.cpp
  pipe_files.cpp
  pipe_obstacle.cpp
  raster_files.cpp
  site_frame.cpp
  site_inputs.cpp
)
target_link_libraries(stickslip_site PUBLIC stickslip_tool_common Threads::Threads
                      PRIVATE stickslip_warnings assimp::assimp CGAL::CGAL)
# GDAL/PROJ read every raster format and CRS; pugixml reads LandXML.
find_package(GDAL REQUIRED)
find_package(pugixml REQUIRED)
target_link_libraries(stickslip_site PRIVATE GDAL::GDAL pugixml::pugixml)
