# What both solvers share (the case and its geometry) and what joins their results (comparison/).
add_subdirectory(geometry)
add_subdirectory(materials)
add_subdirectory(case)
add_subdirectory(discretisation)
add_subdirectory(comparison)
