# Host tool tests, mirroring tools/.
add_subdirectory(common)
add_subdirectory(mesh)
add_subdirectory(machine)
add_subdirectory(sim)
add_subdirectory(site)
add_subdirectory(tables_cli)
add_subdirectory(campaign)
add_subdirectory(link_campaign)
