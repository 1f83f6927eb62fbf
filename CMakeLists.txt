# Manifold_splines: header-only CGAL-style package.
# `cmake -S . -B build && cmake --build build` builds the examples, the tool, the tests and the benchmarks.
cmake_minimum_required(VERSION 3.16)
project(Manifold_splines VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # An empty build type means no optimisation at all; default to Release.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Included by another project (add_subdirectory, FetchContent), only the library is built by default.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(_ms_top_level ON)
else()
  set(_ms_top_level OFF)
endif()
option(MANIFOLD_SPLINES_BUILD_TESTS "Build the test suite" ${_ms_top_level})
option(MANIFOLD_SPLINES_BUILD_EXAMPLES "Build the examples" ${_ms_top_level})
option(MANIFOLD_SPLINES_BUILD_TOOLS "Build the command-line tool" ${_ms_top_level})
option(MANIFOLD_SPLINES_BUILD_BENCHMARKS "Build the benchmarks (needs libbenchmark-dev)" ${_ms_top_level})

# CTest before CGAL: CGAL's CGAL_add_test.cmake declares BUILD_TESTING with default OFF.
if(MANIFOLD_SPLINES_BUILD_TESTS)
  include(CTest)
endif()

# ---- dependencies (Debian 12: libcgal-dev 5.5, libeigen3-dev 3.4, libgmp-dev, libmpfr-dev, libboost-dev)
find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(CGAL_Eigen3_support)
find_package(Boost 1.74 REQUIRED)

# Optional: CHOLMOD (Debian libsuitesparse-dev) for the factorization of large cotan Laplacians.
option(MANIFOLD_SPLINES_WITH_CHOLMOD "Use CHOLMOD's supernodal Cholesky for large meshes when found" ON)
if(MANIFOLD_SPLINES_WITH_CHOLMOD)
  find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
  find_library(CHOLMOD_LIBRARY cholmod)
endif()

# ---- the header-only library target
add_library(Manifold_splines INTERFACE)
add_library(CGAL::Manifold_splines ALIAS Manifold_splines)
target_include_directories(Manifold_splines INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(Manifold_splines INTERFACE cxx_std_17)
target_link_libraries(Manifold_splines INTERFACE CGAL::CGAL CGAL::Eigen3_support)
# The builder's CHOLMOD paths stay in the build tree; the installed package finds CHOLMOD again on
# the user's machine (Manifold_splinesConfig.cmake) and goes without it when it is absent.
set(MANIFOLD_SPLINES_HAS_CHOLMOD OFF)
if(MANIFOLD_SPLINES_WITH_CHOLMOD AND CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY)
  message(STATUS "CHOLMOD found: large Laplacians use the supernodal factorization")
  set(MANIFOLD_SPLINES_HAS_CHOLMOD ON)
  target_include_directories(Manifold_splines INTERFACE $<BUILD_INTERFACE:${CHOLMOD_INCLUDE_DIR}>)
  target_link_libraries(Manifold_splines INTERFACE $<BUILD_INTERFACE:${CHOLMOD_LIBRARY}>)
  target_compile_definitions(Manifold_splines INTERFACE $<BUILD_INTERFACE:CGAL_MANIFOLD_SPLINES_HAS_CHOLMOD>)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/CGAL DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS Manifold_splines EXPORT Manifold_splinesTargets)
install(EXPORT Manifold_splinesTargets NAMESPACE CGAL::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Manifold_splines)
configure_package_config_file(cmake/Manifold_splinesConfig.cmake.in
  ${PROJECT_BINARY_DIR}/Manifold_splinesConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Manifold_splines)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/Manifold_splinesConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/Manifold_splinesConfig.cmake
              ${PROJECT_BINARY_DIR}/Manifold_splinesConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Manifold_splines)

# Real meshes for data-driven tests and benchmarks (absent on a fresh machine: those tests skip).
set(_ms_default_data "${PROJECT_SOURCE_DIR}/../shared/data")
if(NOT EXISTS "${_ms_default_data}")
  set(_ms_default_data "")
endif()
set(MANIFOLD_SPLINES_DATA_DIR "${_ms_default_data}" CACHE PATH "Folder of real test meshes (shared/data)")
# CGAL's own example meshes from Debian's libcgal-demo, unpacked at configure time when present.
set(MANIFOLD_SPLINES_CGAL_DATA_TARBALL "/usr/share/doc/libcgal-dev/data.tar.gz" CACHE FILEPATH
    "CGAL example meshes (Debian libcgal-demo)")
set(MANIFOLD_SPLINES_CGAL_DATA_DIR "")
if(EXISTS "${MANIFOLD_SPLINES_CGAL_DATA_TARBALL}")
  set(_cgal_data "${PROJECT_BINARY_DIR}/cgal_data")
  if(NOT EXISTS "${_cgal_data}/data/meshes")
    file(MAKE_DIRECTORY "${_cgal_data}")
    execute_process(COMMAND ${CMAKE_COMMAND} -E tar xzf "${MANIFOLD_SPLINES_CGAL_DATA_TARBALL}" data/meshes
                    WORKING_DIRECTORY "${_cgal_data}" RESULT_VARIABLE _tar_rc OUTPUT_QUIET ERROR_QUIET)
  endif()
  if(EXISTS "${_cgal_data}/data/meshes")
    set(MANIFOLD_SPLINES_CGAL_DATA_DIR "${_cgal_data}/data/meshes")
  endif()
endif()

# Shared settings for every executable of the project.
add_library(ms_project_options INTERFACE)
target_link_libraries(ms_project_options INTERFACE CGAL::Manifold_splines)
target_compile_options(ms_project_options INTERFACE -Wall -Wextra -Wno-unused-parameter)

if(MANIFOLD_SPLINES_BUILD_TOOLS OR MANIFOLD_SPLINES_BUILD_EXAMPLES OR MANIFOLD_SPLINES_BUILD_BENCHMARKS)
  find_package(nlohmann_json 3.10 REQUIRED)
  find_package(CLI11 REQUIRED)
endif()

if(MANIFOLD_SPLINES_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(MANIFOLD_SPLINES_BUILD_EXAMPLES)
  add_subdirectory(examples/Manifold_splines)
endif()
if(MANIFOLD_SPLINES_BUILD_TESTS AND BUILD_TESTING)
  add_subdirectory(test/Manifold_splines)
endif()
if(MANIFOLD_SPLINES_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(benchmark/Manifold_splines)
  else()
    message(STATUS "Google Benchmark not found: benchmarks are not built (apt-get install libbenchmark-dev)")
  endif()
endif()

# libFuzzer harnesses of the readers and the pipeline (clang only; scripts/fuzz.sh builds and runs them)
option(MANIFOLD_SPLINES_BUILD_FUZZERS "Build the libFuzzer harnesses (needs clang)" OFF)
if(MANIFOLD_SPLINES_BUILD_FUZZERS)
  add_subdirectory(test/Manifold_splines/fuzz fuzz)
endif()
