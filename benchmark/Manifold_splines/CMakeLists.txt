# Benchmarks (Google Benchmark; run with --benchmark_format=json for machine-readable output).
add_executable(bench_triangular_bspline bench_triangular_bspline.cpp)
target_link_libraries(bench_triangular_bspline PRIVATE ms_project_options benchmark::benchmark)
target_compile_options(bench_triangular_bspline PRIVATE -O3)

# Per-stage timings of the 1-form pipeline on real meshes (plain timed driver with JSON output).
add_executable(bench_one_form bench_one_form.cpp)
target_link_libraries(bench_one_form PRIVATE ms_project_options nlohmann_json::nlohmann_json)
target_compile_definitions(bench_one_form PRIVATE MS_BENCH_DATA_DIR_DEFAULT="${MANIFOLD_SPLINES_DATA_DIR}")
target_compile_options(bench_one_form PRIVATE -O3)
