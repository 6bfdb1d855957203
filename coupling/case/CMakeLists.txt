# The case file: schema, YAML reading with file:line:col errors, --set overrides, validation.
add_library(isph_case case_error.cpp schema.cpp case_tree.cpp overrides.cpp load_case.cpp
            restart_identity.cpp yaml_restrictions.cpp)
target_include_directories(isph_case PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isph_case PUBLIC isph_geometry isph_materials yaml-cpp)
