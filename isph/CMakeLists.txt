# The particle solver: library layers bottom-up, then the `isph` command. The folders show the
# architecture (docs/architecture.md); the libraries group them by what links against what.

# Version and commit of the build, for outputs (run/) and the command line (app/).
add_library(isph_build_info ${ISPH_VERSION_OUTPUT})
add_dependencies(isph_build_info isph_version_stamp)
target_include_directories(isph_build_info PUBLIC ${PROJECT_SOURCE_DIR})

# HDF5 snapshots and checkpoints of the particle field table, XDMF, atomic files.
add_library(isph_io io/atomic_file.cpp io/hdf5_file.cpp io/particle_fields.cpp io/particle_snapshot.cpp io/checkpoint.cpp)
target_include_directories(isph_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isph_io PUBLIC isph_geometry PRIVATE HDF5::HDF5 MPI::MPI_C)

# The PPE's linear solvers behind one interface (Eigen Krylov + Jacobi; hypre BoomerAMG).
find_path(HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre REQUIRED)
find_library(HYPRE_LIBRARY NAMES HYPRE REQUIRED)
add_library(isph_ppe ppe/eigen_solver.cpp ppe/hypre_solver.cpp ppe/amg_vcycle.cpp ppe/bicgstab.cpp ppe/gmres.cpp ppe/krylov.cpp
  ppe/pattern_reach.cpp)
target_include_directories(isph_ppe PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(isph_ppe SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR})
target_link_libraries(isph_ppe PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE ${HYPRE_LIBRARY} MPI::MPI_CXX)

# The projection step and everything it is made of. Schemes are one file each (globbed: adding a
# scheme is its file and its line in schemes/registry.cpp).
file(GLOB ISPH_SCHEME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/schemes/*.cpp)
add_library(isph_solver
  neighbours/cell_index.cpp neighbours/neighbour_list.cpp neighbours/neighbour_search.cpp
  kernel/lattice_sums.cpp kernel/lattice_table.cpp
  step/step_context.cpp
  porous/porous_state.cpp porous/skeleton_field.cpp porous/skeleton_table.cpp
  boundaries/wall_extrapolation.cpp boundaries/open_boundaries.cpp
  operators/kernel_sums.cpp operators/velocity_divergence.cpp
  free_surface/free_surface.cpp
  ppe/ppe_source.cpp ppe/pressure_equation.cpp ppe/floating_components.cpp
  ${ISPH_SCHEME_SOURCES}
  projection/predictor.cpp projection/corrector.cpp projection/move_particles.cpp projection/time_step.cpp
  projection/isph_solver.cpp projection/step_description.cpp
  diagnostics/state_check.cpp diagnostics/divergence_error.cpp diagnostics/volumes.cpp diagnostics/probes.cpp)
target_include_directories(isph_solver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isph_solver PUBLIC isph_case isph_ppe OpenMP::OpenMP_CXX)

# A run's starting point: the complete case schema (with the schemes' keys) and the initial particles.
add_library(isph_setup setup/case_schema.cpp setup/initial_particles.cpp setup/seepage_start.cpp
            setup/continuum_reference.cpp)
target_include_directories(isph_setup PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isph_setup PUBLIC isph_solver isph_particle_layout isph_reference)

# The run driver: time loop, outputs, probes, checkpoints.
add_library(isph_run run/simulation.cpp run/run_outputs.cpp run/steady_state.cpp)
target_include_directories(isph_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isph_run PUBLIC isph_solver isph_setup isph_io nlohmann_json::nlohmann_json PRIVATE isph_build_info)

# The command line; `isph seepage` through the deal.II-free reference/seepage.hpp.
add_library(isph_app app/cli.cpp app/check_command.cpp app/run_command.cpp app/schemes_command.cpp
            app/setup_report.cpp app/seepage_command.cpp app/compare_command.cpp app/compare_variants.cpp
            app/compare_profiles.cpp app/case_budget.cpp)
target_include_directories(isph_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isph_app PUBLIC isph_run isph_setup isph_io nlohmann_json::nlohmann_json
                      PRIVATE isph_build_info CLI11::CLI11 isph_reference isph_comparison isph_resource_estimate)
target_compile_definitions(isph_app PRIVATE ISPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(isph app/main.cpp)
target_link_libraries(isph PRIVATE isph_app)
