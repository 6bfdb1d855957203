# The deal.II Darcy–Forchheimer seepage reference. Only this directory (and the coupling targets
# that sample its solutions) links deal.II. deal.II translation units are few: the zone
# triangulation, the solver (set-up and assembly, the nonlinear solve, the upstream-level search,
# refinement), its output; the 1-D Dupuit model needs no deal.II.
add_library(isph_reference zone_triangulation.cpp seepage_problem.cpp seepage_solve.cpp upstream_level.cpp
            seepage_refine.cpp seepage_output.cpp dupuit.cpp)
target_include_directories(isph_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isph_reference PUBLIC isph_zone_mesh isph_dealii)
