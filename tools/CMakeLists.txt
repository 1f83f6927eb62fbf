# The command-line tool: a thin layer over the headers (parsing, progress, JSON, atomic outputs).
add_executable(manifold_splines manifold_splines.cpp)
target_link_libraries(manifold_splines PRIVATE ms_project_options nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_definitions(manifold_splines PRIVATE MANIFOLD_SPLINES_VERSION="${PROJECT_VERSION}"
  MANIFOLD_SPLINES_CGAL_DATA_DIR="${MANIFOLD_SPLINES_CGAL_DATA_DIR}")
target_include_directories(manifold_splines PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
