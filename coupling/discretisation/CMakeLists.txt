# How a case's geometry becomes particles (the ISPH initial layout) or cells (the zone mesh of
# the continuum reference).
add_library(isph_particle_layout particle_layout.cpp)
target_include_directories(isph_particle_layout PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isph_particle_layout PUBLIC isph_case)

add_library(isph_zone_mesh zone_mesh.cpp)
target_include_directories(isph_zone_mesh PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isph_zone_mesh PUBLIC isph_case PRIVATE Gmsh::gmsh OpenMP::OpenMP_CXX)

# What a case will ask of the machine, from its geometry alone (refused before any allocation).
add_library(isph_resource_estimate resource_estimate.cpp)
target_include_directories(isph_resource_estimate PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isph_resource_estimate PUBLIC isph_case)
