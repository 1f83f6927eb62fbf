# Benchmarks (Google Benchmark; run with --benchmark_format=json for machine-readable output).
add_executable(bench_triangular_bspline bench_triangular_bspline.cpp)
target_link_libraries(bench_triangular_bspline PRIVATE ms_project_options benchmark::benchmark)
target_compile_options(bench_triangular_bspline PRIVATE -O3)

# Per-stage timings of the 1-form pipeline on real meshes (plain timed driver with JSON output).
add_executable(bench_one_form bench_one_form.cpp)
target_link_libraries(bench_one_form PRIVATE ms_project_options nlohmann_json::nlohmann_json)
target_compile_definitions(bench_one_form PRIVATE MS_BENCH_DATA_DIR_DEFAULT="${MANIFOLD_SPLINES_DATA_DIR}")
target_compile_options(bench_one_form PRIVATE -O3)

# Manifold (Triangular_bspline_3) stencil construction/application and direct evaluation on real meshes,
# against OpenSubdiv 3.5 Loop limit stencils and patch evaluation (Debian libosd-dev) when found.
# OpenSubdiv's CMake config is broken on Debian: find the library and headers directly.
add_executable(bench_manifold_spline bench_manifold_spline.cpp)
target_link_libraries(bench_manifold_spline PRIVATE ms_project_options benchmark::benchmark)
target_compile_definitions(bench_manifold_spline PRIVATE MS_BENCH_DATA_DIR_DEFAULT="${MANIFOLD_SPLINES_DATA_DIR}")
target_compile_options(bench_manifold_spline PRIVATE -O3)
find_library(MS_OSDCPU_LIBRARY osdCPU)
find_path(MS_OSD_INCLUDE_DIR opensubdiv/far/stencilTableFactory.h)
if(MS_OSDCPU_LIBRARY AND MS_OSD_INCLUDE_DIR)
  target_include_directories(bench_manifold_spline SYSTEM PRIVATE ${MS_OSD_INCLUDE_DIR})
  target_link_libraries(bench_manifold_spline PRIVATE ${MS_OSDCPU_LIBRARY})
  target_compile_definitions(bench_manifold_spline PRIVATE MS_BENCH_WITH_OPENSUBDIV=1)
  message(STATUS "bench_manifold_spline: OpenSubdiv found (${MS_OSDCPU_LIBRARY}), comparison entries built")
else()
  message(STATUS "bench_manifold_spline: OpenSubdiv (libosdCPU, headers) not found: built without its entries (apt-get install libosd-dev)")
endif()

# Error against control points and time per stage of the fitting pipeline on real meshes (plain driver, JSON).
add_executable(bench_fitting bench_fitting.cpp)
target_link_libraries(bench_fitting PRIVATE ms_project_options nlohmann_json::nlohmann_json)
target_compile_definitions(bench_fitting PRIVATE MS_BENCH_DATA_DIR_DEFAULT="${MANIFOLD_SPLINES_DATA_DIR}")
target_compile_options(bench_fitting PRIVATE -O3)

# The polycube map stage on real meshes: time per stage, corners, distortion (plain driver, JSON).
add_executable(bench_polycube bench_polycube.cpp)
target_link_libraries(bench_polycube PRIVATE ms_project_options nlohmann_json::nlohmann_json)
target_compile_definitions(bench_polycube PRIVATE MS_BENCH_DATA_DIR_DEFAULT="${MANIFOLD_SPLINES_DATA_DIR}")
target_compile_options(bench_polycube PRIVATE -O3)
