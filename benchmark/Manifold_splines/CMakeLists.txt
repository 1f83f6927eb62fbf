# Benchmarks (Google Benchmark; run with --benchmark_format=json for machine-readable output).
add_executable(bench_triangular_bspline bench_triangular_bspline.cpp)
target_link_libraries(bench_triangular_bspline PRIVATE ms_project_options benchmark::benchmark)
target_compile_options(bench_triangular_bspline PRIVATE -O3)
