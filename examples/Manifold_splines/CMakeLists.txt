# Small example programs; each one is also run as a test.
add_executable(planar_triangular_bspline planar_triangular_bspline.cpp)
target_link_libraries(planar_triangular_bspline PRIVATE ms_project_options)

add_executable(validate_mesh validate_mesh.cpp)
target_link_libraries(validate_mesh PRIVATE ms_project_options)

add_executable(manifold_spline_torus manifold_spline_torus.cpp)
target_link_libraries(manifold_spline_torus PRIVATE ms_project_options)

add_executable(affine_atlas_flat_torus affine_atlas_flat_torus.cpp)
target_link_libraries(affine_atlas_flat_torus PRIVATE ms_project_options)

add_executable(holomorphic_one_form holomorphic_one_form.cpp)
target_link_libraries(holomorphic_one_form PRIVATE ms_project_options)

add_executable(fit_surface fit_surface.cpp)
target_link_libraries(fit_surface PRIVATE ms_project_options)

add_executable(polycube_map polycube_map.cpp)
target_link_libraries(polycube_map PRIVATE ms_project_options)

add_executable(polycube_given polycube_given.cpp)
target_link_libraries(polycube_given PRIVATE ms_project_options)

add_executable(polycube_spline polycube_spline.cpp)
target_link_libraries(polycube_spline PRIVATE ms_project_options)

if(BUILD_TESTING)
  add_test(NAME example.planar_triangular_bspline COMMAND planar_triangular_bspline)
  add_test(NAME example.affine_atlas_flat_torus COMMAND affine_atlas_flat_torus)
  add_test(NAME example.manifold_spline_torus COMMAND manifold_spline_torus)
  # on its generated default, a torus of revolution
  add_test(NAME example.holomorphic_one_form COMMAND holomorphic_one_form)
  add_test(NAME example.fit_surface COMMAND fit_surface)
  add_test(NAME example.polycube_map COMMAND polycube_map)
  if(MANIFOLD_SPLINES_CGAL_DATA_DIR AND EXISTS "${MANIFOLD_SPLINES_CGAL_DATA_DIR}/joint.off")
    add_test(NAME example.polycube_map_joint COMMAND polycube_map "${MANIFOLD_SPLINES_CGAL_DATA_DIR}/joint.off")
  endif()
  # a polycube spline on CGAL's eight.off (genus 2)
  if(MANIFOLD_SPLINES_CGAL_DATA_DIR AND EXISTS "${MANIFOLD_SPLINES_CGAL_DATA_DIR}/eight.off")
    add_test(NAME example.polycube_spline COMMAND polycube_spline "${MANIFOLD_SPLINES_CGAL_DATA_DIR}/eight.off"
             "${CMAKE_CURRENT_BINARY_DIR}/eight.psp")
  endif()
  # a rounded L through the L polycube; CGAL's ellipsoid through its bounding box
  add_test(NAME example.polycube_given COMMAND polycube_given)
  if(MANIFOLD_SPLINES_CGAL_DATA_DIR AND EXISTS "${MANIFOLD_SPLINES_CGAL_DATA_DIR}/ellipsoid.off")
    add_test(NAME example.polycube_given_ellipsoid COMMAND polycube_given "${MANIFOLD_SPLINES_CGAL_DATA_DIR}/ellipsoid.off")
  endif()
  # validate_mesh on one of CGAL's example meshes (Debian libcgal-demo); skipped when absent
  set(_ms_example_mesh "${MANIFOLD_SPLINES_CGAL_DATA_DIR}/elephant.off")
  if(MANIFOLD_SPLINES_CGAL_DATA_DIR AND EXISTS "${_ms_example_mesh}")
    add_test(NAME example.validate_mesh COMMAND validate_mesh "${_ms_example_mesh}")
  else()
    add_test(NAME example.validate_mesh COMMAND ${CMAKE_COMMAND} -E echo "CGAL example meshes not installed (apt-get install libcgal-demo)")
    set_tests_properties(example.validate_mesh PROPERTIES SKIP_REGULAR_EXPRESSION "not installed")
  endif()
endif()
