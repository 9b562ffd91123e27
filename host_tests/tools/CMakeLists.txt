# Host tool tests, mirroring tools/.
add_subdirectory(mesh)
