# GoogleTest suites, one executable per layer so each links only what it tests; every test is a
# ctest entry (gtest_discover_tests). Physics tests state their tolerance and its justification.
include(GoogleTest)

# Validation data shared with the design notes (../shared/data next to the checkout).
set(ISPH_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "validation data directory")

function(isph_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBRARIES} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ISPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             ISPH_SHARED_DATA_DIR="${ISPH_SHARED_DATA_DIR}")
  # One OpenMP thread per test process: `ctest -j 2` already fills the cores, and two 2-thread
  # OpenMP teams on 2 cores spin against each other (the suite took 6 min instead of 3). Tests
  # that need threads ask for them (`--threads 2`).
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name} ENVIRONMENT "OMP_NUM_THREADS=1")
endfunction()

isph_test(test_coupling
  SOURCES case/test_case_loading.cpp case/test_malformed_cases.cpp case/test_schema.cpp
          geometry/test_polygon.cpp materials/test_resistance.cpp
          discretisation/test_particle_layout.cpp discretisation/test_zone_mesh.cpp
          comparison/test_measured_profiles.cpp
  LIBRARIES isph_particle_layout isph_zone_mesh isph_setup isph_comparison)

isph_test(test_solver
  SOURCES solver/test_kernel.cpp solver/test_neighbours.cpp solver/test_linear_solvers.cpp
          solver/test_pressure_equation.cpp solver/test_pattern_reach.cpp solver/test_state_check.cpp
          solver/test_probes.cpp
          solver/test_open_boundaries.cpp solver/test_kernel_sums.cpp solver/test_threaded_amg.cpp
          io/test_particle_fields.cpp
  LIBRARIES isph_solver isph_setup isph_io isph_run)

# Verification of the solver against closed forms and data (longer runs).
isph_test(test_verification
  SOURCES solver/test_hydrostatics.cpp solver/test_channel_flow.cpp solver/test_dam_break.cpp
  LIBRARIES isph_solver isph_setup)

# Verification of the mixture-theory porous physics.
isph_test(test_porous
  SOURCES porous/test_porous_channels.cpp porous/test_porous_state.cpp porous/test_skeleton_table.cpp porous/test_unsaturated_filling.cpp
  LIBRARIES isph_solver isph_setup)

isph_test(test_isph
  SOURCES io/test_snapshot.cpp app/test_cli.cpp app/test_run.cpp app/test_rockfill_dam.cpp app/test_liu_profiles.cpp
          app/test_hostile_input.cpp
  LIBRARIES isph_app isph_comparison HDF5::HDF5 MPI::MPI_C)

isph_test(test_reference
  SOURCES reference/test_zone_triangulation.cpp reference/test_constitutive.cpp reference/test_seepage.cpp
  LIBRARIES isph_reference isph_setup)

# The regression driver of behaviour-preserving changes (scripts/regression-check.sh); not a test.
add_executable(isph_state_driver regression/state_driver.cpp)
target_link_libraries(isph_state_driver PRIVATE isph_setup isph_io)

# End to end, as a user runs it: the `isph` binary on a shipped case, its output read by h5py.
find_program(DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME cli.check_rockfill_dam_h5py
         COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/app/check_output_h5py.py
                 $<TARGET_FILE:isph> ${PROJECT_SOURCE_DIR}/cases/rockfill_dam/case.yaml
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_check_rockfill_dam)
# Ctrl-C and SIGTERM sent to the binary: a run stops with a whole checkpoint, a solve leaves nothing.
add_test(NAME cli.signals
         COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/app/check_signals.py
                 $<TARGET_FILE:isph> ${PROJECT_SOURCE_DIR}/cases ${CMAKE_CURRENT_BINARY_DIR}/cli_signals)

# The mutation fuzzer of hostile input (issue 12, docs/hostile-input.md): a short deterministic batch
# of case mutants (`isph check`) and checkpoint mutants (`isph run --restart`), about 45 s of CPU on one
# core. Seed 1: the same mutants as the first ones of the long batch (`--count 5000
# --checkpoint-count 500`); a failing mutant is kept under fuzz_failures/ with its command.
add_test(NAME fuzz.short_batch
         COMMAND ${DEBIAN_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/fuzz_inputs.py --mode all --count 40
                 --checkpoint-count 8 --seed 1 --timeout 20 --isph $<TARGET_FILE:isph>
                 --keep-failures ${CMAKE_CURRENT_BINARY_DIR}/fuzz_failures
                 --summary ${CMAKE_CURRENT_BINARY_DIR}/fuzz_short_batch.csv)
set_tests_properties(fuzz.short_batch PROPERTIES LABELS fuzz TIMEOUT 900 ENVIRONMENT "OMP_NUM_THREADS=1")

# The fast tests under AddressSanitizer + UndefinedBehaviorSanitizer (issue 12): on demand only, as
# `ISPH_SANITIZE_CHECK=1 ctest --test-dir build -L sanitize` (it builds build-sanitize/ and takes about
# an hour on 2 cores, docs/hostile-input.md); a plain ctest run reports it as skipped.
add_test(NAME sanitize.fast_tests
         COMMAND sh -c "if [ \"\${ISPH_SANITIZE_CHECK:-0}\" = 1 ]; then exec '${PROJECT_SOURCE_DIR}/scripts/sanitize-check'; fi; echo 'skipped: set ISPH_SANITIZE_CHECK=1 to build and run the sanitizer job'; exit 77")
set_tests_properties(sanitize.fast_tests PROPERTIES LABELS sanitize SKIP_RETURN_CODE 77 TIMEOUT 14400)
