# Performance harness (run by hand or by bench/run_isph_bench.sh; results in docs/performance.md).
add_executable(isph_bench isph_bench.cpp)
target_link_libraries(isph_bench PRIVATE isph_solver isph_setup CLI11::CLI11)
target_compile_definitions(isph_bench PRIVATE ISPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
