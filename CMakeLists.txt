cmake_minimum_required(VERSION 3.25)
project(isph VERSION 0.1.0 DESCRIPTION "Enhanced ISPH mixture-theory solver for flow through porous media"
        LANGUAGES C CXX)

# ---------------------------------------------------------------------------------------------
# Build settings: Release by default, C++17 (deal.II 9.4 requires it), warnings on and clean.
# ---------------------------------------------------------------------------------------------
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra)
# No errno from the math functions: std::sqrt in a pair loop is then one instruction instead of a
# call kept for a negative argument (which would spill the loop's sums); the values are the same.
add_compile_options(-fno-math-errno)
# ASan+UBSan on our own targets: memory errors and undefined behaviour abort the test that hits
# them (scripts/sanitize-check, issue 12). Third-party libraries stay uninstrumented.
option(ISPH_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(ISPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Profile-guided optimisation (docs/performance.md, "The profile-guided build"): scripts/setup builds
# isph_bench instrumented (generate), runs it on a few shipped cases and builds the tree with that
# profile (use). The arithmetic is the same (no floating-point option changes): only branch layout,
# inlining and unrolling follow the measured counts. Paths in the profile are relative to the build
# directory, so the instrumented tree and the real one may lie in different places.
set(ISPH_PGO "off" CACHE STRING "Profile-guided optimisation: off, generate or use")
set_property(CACHE ISPH_PGO PROPERTY STRINGS off generate use)
set(ISPH_PGO_DIR "" CACHE PATH "The directory the profile is written to (generate) or read from (use)")
if(ISPH_PGO STREQUAL "generate" OR ISPH_PGO STREQUAL "use")
  if(NOT ISPH_PGO_DIR)
    message(FATAL_ERROR "ISPH_PGO=${ISPH_PGO} needs ISPH_PGO_DIR, the profile's directory")
  endif()
  if(ISPH_PGO STREQUAL "generate")
    # Atomic counters: the training runs on two OpenMP threads.
    add_compile_options(-fprofile-generate=${ISPH_PGO_DIR} -fprofile-update=prefer-atomic
                        -fprofile-prefix-path=${CMAKE_BINARY_DIR})
    add_link_options(-fprofile-generate=${ISPH_PGO_DIR})
  else()
    # Code the training never ran (other cases' physics, the tests) is optimised as without a profile;
    # a function edited since the training is too, with a warning, not GCC's default error (re-run
    # scripts/setup to train again).
    add_compile_options(-fprofile-use=${ISPH_PGO_DIR} -fprofile-partial-training -Wno-missing-profile
                        -Wno-error=coverage-mismatch -fprofile-prefix-path=${CMAKE_BINARY_DIR})
  endif()
elseif(NOT ISPH_PGO STREQUAL "off")
  message(FATAL_ERROR "ISPH_PGO must be off, generate or use, not '${ISPH_PGO}'")
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(IsphVersion)

# ---------------------------------------------------------------------------------------------
# Dependencies (all Debian 12 packages, installed by scripts/install-deps.sh).
# ---------------------------------------------------------------------------------------------
find_package(yaml-cpp REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# The MPI build of HDF5: the one deal.II links, so a process that holds both solvers has a single
# HDF5, and the one later MPI-parallel output needs. Serial use needs no MPI_Init.
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(GTest REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
include(FindGmsh)
# deal.II only for the reference solver and the coupling layer that samples it, through one
# interface target (its headers as system headers, debug or release library by build type).
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} /usr/share/cmake/deal.II)
include(${DEAL_II_TARGET_CONFIG})  # the imported deal.ii / deal.ii.g targets and their dependencies
add_library(isph_dealii INTERFACE)
target_include_directories(isph_dealii SYSTEM INTERFACE ${DEAL_II_INCLUDE_DIRS})
target_compile_definitions(isph_dealii INTERFACE ${DEAL_II_USER_DEFINITIONS}
  $<IF:$<CONFIG:Debug>,${DEAL_II_USER_DEFINITIONS_DEBUG},${DEAL_II_USER_DEFINITIONS_RELEASE}>)
target_link_libraries(isph_dealii INTERFACE $<IF:$<CONFIG:Debug>,${DEAL_II_TARGET_DEBUG},${DEAL_II_TARGET_RELEASE}>)

enable_testing()

# ---------------------------------------------------------------------------------------------
# The architecture, bottom up:
#   coupling/case       the case file: schema, YAML reading, validation, --set overrides
#   coupling/materials  porous resistance closures (one source of truth for both solvers)
#   coupling/geometry   polygons, particle lattices, the zone mesh of the porous body
#   isph/               the particle solver library and the `isph` command
#   reference/          the deal.II Darcy–Forchheimer seepage solver
# ---------------------------------------------------------------------------------------------
add_subdirectory(coupling)
add_subdirectory(isph)
add_subdirectory(reference)
add_subdirectory(tests)
add_subdirectory(bench)
