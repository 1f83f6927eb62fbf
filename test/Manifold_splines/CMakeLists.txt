# One executable per area, all sharing one precompiled header so the 2-core machine compiles them fast.
find_package(GTest REQUIRED)

set(MS_TEST_SKIP_CODE 77)

add_library(ms_test_support STATIC test_main.cpp)
target_link_libraries(ms_test_support PUBLIC ms_project_options GTest::gtest)
# Tests always run with assertions on, even in Release (NDEBUG would remove every CGAL_assertion).
target_compile_options(ms_test_support PUBLIC -UNDEBUG)
target_compile_definitions(ms_test_support PUBLIC
  MS_TEST_SKIP_CODE=${MS_TEST_SKIP_CODE}
  MS_DATA_DIR="${MANIFOLD_SPLINES_DATA_DIR}"
  MS_CGAL_DATA_DIR="${MANIFOLD_SPLINES_CGAL_DATA_DIR}")
target_precompile_headers(ms_test_support PUBLIC test_pch.h)

# ms_add_test(<area> <sources...>): builds test_<area>; each ctest entry runs a gtest filter.
function(ms_add_test area)
  add_executable(test_${area} ${ARGN})
  target_link_libraries(test_${area} PRIVATE ms_test_support)
  target_precompile_headers(test_${area} REUSE_FROM ms_test_support)
endfunction()

# ms_add_ctest(<name> <area> <gtest filter>): a ctest entry; exit code 77 means "skipped" (data absent).
function(ms_add_ctest name area filter)
  add_test(NAME ${name} COMMAND test_${area} --gtest_filter=${filter})
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE ${MS_TEST_SKIP_CODE} LABELS ${area})
endfunction()

ms_add_test(triangular_bspline test_triangular_bspline.cpp)
ms_add_ctest(triangular_bspline.basis triangular_bspline "Basis*:Worked_example*:Configuration*")
ms_add_ctest(triangular_bspline.smoothness triangular_bspline "Smoothness*:Derivatives*")
ms_add_ctest(triangular_bspline.invariance triangular_bspline "Invariance*:Kernels*:Errors*")

# the other areas: one executable each, generated inputs and real meshes (skipped without data)
foreach(area validation topology_forms affine_atlas manifold_spline)
  ms_add_test(${area} test_${area}.cpp)
endforeach()
ms_add_test(fitting test_fitting.cpp test_hole_regions.cpp)
ms_add_ctest(validation.generated validation "Generated*")
ms_add_ctest(validation.real_meshes validation "RealMesh*")
ms_add_ctest(topology_forms.generated topology_forms "Generated*")
ms_add_ctest(topology_forms.real_meshes topology_forms "RealMesh*")
ms_add_ctest(affine_atlas.generated affine_atlas "Generated*:Concept*")
ms_add_ctest(affine_atlas.real_meshes affine_atlas "RealMesh*")
ms_add_ctest(manifold_spline.generated manifold_spline "Generated*:Concept*")
ms_add_ctest(manifold_spline.real_meshes manifold_spline "*RealMesh*")
ms_add_ctest(fitting.generated fitting "Generated*")
ms_add_ctest(fitting.real_meshes fitting "*RealMesh*")
ms_add_test(polycube test_polycube.cpp test_polycube_sphere.cpp test_polycube_spline.cpp)
ms_add_ctest(polycube.generated polycube "Generated*")
ms_add_ctest(polycube.real_meshes polycube "RealMesh*")

# The command-line tool and the examples are run by tests too.
if(TARGET manifold_splines)
  add_test(NAME tool.help COMMAND manifold_splines --help)
  add_test(NAME tool.version COMMAND manifold_splines --version)
  add_test(NAME tool.demo COMMAND ${CMAKE_COMMAND}
    -DTOOL=$<TARGET_FILE:manifold_splines> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/tool_demo_out
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_tool_demo.cmake)
  add_test(NAME tool.bad_arguments COMMAND manifold_splines demo --degree 9 --output ${CMAKE_CURRENT_BINARY_DIR}/bad_out)
  set_tests_properties(tool.bad_arguments PROPERTIES WILL_FAIL TRUE)
  add_test(NAME tool.build COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:manifold_splines>
    -DMESH=${MANIFOLD_SPLINES_CGAL_DATA_DIR}/eight.off -DOUT=${CMAKE_CURRENT_BINARY_DIR}/tool_build
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_tool_build.cmake)
  set_tests_properties(tool.build PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
  # fit of a field that misses its tolerance (exit 2, outputs written) and of a bad field file (exit 1)
  add_test(NAME tool.fit_field COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:manifold_splines>
    -DMESH=${MANIFOLD_SPLINES_CGAL_DATA_DIR}/knot1.off -DOUT=${CMAKE_CURRENT_BINARY_DIR}/tool_fit_field
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_tool_fit.cmake)
  set_tests_properties(tool.fit_field PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
  # fit of a field given as a per-vertex property of a PLY (generated torus, exit 0) and of a PLY field
  # with another vertex count (exit 1, no outputs); needs no data
  add_test(NAME tool.fit_field_ply COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:manifold_splines>
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/tool_fit_field_ply
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_tool_fit_field_ply.cmake)
  # one-form on a real mesh (exit 0, outputs), on a bad mesh (exit 1, no outputs); skipped without data
  add_test(NAME tool.one_form COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:manifold_splines>
    -DDATA=${MANIFOLD_SPLINES_DATA_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/tool_one_form
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_tool_one_form.cmake)
  set_tests_properties(tool.one_form PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
  # polycube on CGAL's joint.off: outputs, 0 flipped triangles, labels round trip, bad labels and open mesh exit 1;
  # sphere.off through the given cube_quad.off with landmarks; a landmark out of range exits 1
  add_test(NAME tool.polycube COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:manifold_splines>
    -DMESHES=${MANIFOLD_SPLINES_CGAL_DATA_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/tool_polycube
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_tool_polycube.cmake)
  set_tests_properties(tool.polycube PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
  # fit --atlas polycube on CGAL's eight.off: outputs and JSON, exit code matching tolerance_met; open mesh exits 1
  add_test(NAME tool.fit_polycube COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:manifold_splines>
    -DMESHES=${MANIFOLD_SPLINES_CGAL_DATA_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/tool_fit_polycube
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_tool_fit_polycube.cmake)
  set_tests_properties(tool.fit_polycube PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
  # a numerical self-check failure (spurious zero clusters left on cgal_femur.off): exit 3, no output folder
  add_test(NAME tool.one_form_self_check COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:manifold_splines>
    -DDATA=${MANIFOLD_SPLINES_DATA_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/tool_one_form_self_check -DCASE=self_check
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_tool_one_form.cmake)
  set_tests_properties(tool.one_form_self_check PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
  # what the tool promises about files, arguments and exit codes (generated inputs, no data needed)
  foreach(case existing_foreign_folder overwrite_keeps_other_files previous_output_replaced output_holds_input
          output_dot trailing_slash symlinked_output json_is_input json_unwritable json_is_folder
          stale_staging_removed interrupted interrupted_while_writing concurrent_writers numeric_options field_trailing_text
          folder_as_input unreferenced_vertex valid_open_torus one_form_disk)
    add_test(NAME tool.safety.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tool_safety.sh
      $<TARGET_FILE:manifold_splines> ${CMAKE_CURRENT_BINARY_DIR}/tool_safety ${case})
    set_tests_properties(tool.safety.${case} PROPERTIES LABELS tool TIMEOUT 300)
  endforeach()
endif()

# Fuzz harnesses: their seed corpora replayed as ordinary tests (fuzz_replay.<harness>).
add_subdirectory(fuzz)
