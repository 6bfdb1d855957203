# What `isph compare` checks a particle run against: the continuum reference (it samples the FE
# solution at the run's points) or measured free-surface profiles; it reads the run's outputs with
# the particle solver's probes.
add_library(isph_comparison seepage_comparison.cpp measured_profiles.cpp run_records.cpp profile_comparison.cpp
            profile_tables.cpp)
target_include_directories(isph_comparison PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isph_comparison PUBLIC isph_case isph_reference PRIVATE isph_particle_layout isph_solver isph_run isph_io
                      nlohmann_json::nlohmann_json)
