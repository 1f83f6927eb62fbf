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

add_executable(fit_genus2_polyhedron fit_genus2_polyhedron.cpp)
target_link_libraries(fit_genus2_polyhedron PRIVATE ms_project_options)

add_executable(fit_scalar_field fit_scalar_field.cpp)
target_link_libraries(fit_scalar_field PRIVATE ms_project_options)

if(BUILD_TESTING)
  # A test on one of CGAL's example meshes (Debian libcgal-demo), which the top-level CMakeLists.txt
  # unpacks into MANIFOLD_SPLINES_CGAL_DATA_DIR (.../data/meshes): the command runs with CGAL_DATA_DIR
  # set to .../data, so that CGAL::data_file_path("meshes/MESH") finds an example's default input; the
  # test is reported as skipped when MESH is absent.
  function(ms_add_data_example_test name mesh)
    if(MANIFOLD_SPLINES_CGAL_DATA_DIR AND EXISTS "${MANIFOLD_SPLINES_CGAL_DATA_DIR}/${mesh}")
      get_filename_component(_cgal_data_dir "${MANIFOLD_SPLINES_CGAL_DATA_DIR}" DIRECTORY)
      add_test(NAME ${name} COMMAND ${ARGN})
      set_tests_properties(${name} PROPERTIES ENVIRONMENT "CGAL_DATA_DIR=${_cgal_data_dir}")
    else()
      add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -E echo
               "CGAL example mesh ${mesh} not installed (apt-get install libcgal-demo)")
      set_tests_properties(${name} PROPERTIES SKIP_REGULAR_EXPRESSION "not installed")
    endif()
  endfunction()
  set(_ms_meshes "${MANIFOLD_SPLINES_CGAL_DATA_DIR}")

  add_test(NAME example.planar_triangular_bspline COMMAND planar_triangular_bspline)
  # on the generated torus of generated_torus.h
  add_test(NAME example.affine_atlas_flat_torus COMMAND affine_atlas_flat_torus)
  add_test(NAME example.manifold_spline_torus COMMAND manifold_spline_torus)
  add_test(NAME example.holomorphic_one_form COMMAND holomorphic_one_form)
  # and on CGAL's eight.off (genus 2: two simple zeros)
  ms_add_data_example_test(example.holomorphic_one_form_eight eight.off holomorphic_one_form "${_ms_meshes}/eight.off")
  # on their defaults: knot1.off (genus 1) and handle.off (genus 0, the field x y + z)
  ms_add_data_example_test(example.fit_surface knot1.off fit_surface)
  ms_add_data_example_test(example.fit_scalar_field handle.off fit_scalar_field)
  # eight.off (genus 2) in a Polyhedron_3, the fitted surface written as PLY into the build tree
  ms_add_data_example_test(example.fit_genus2_polyhedron eight.off fit_genus2_polyhedron "${_ms_meshes}/eight.off"
                           "${CMAKE_CURRENT_BINARY_DIR}/eight_fitted_surface.ply")
  add_test(NAME example.polycube_map COMMAND polycube_map)
  ms_add_data_example_test(example.polycube_map_joint joint.off polycube_map "${_ms_meshes}/joint.off")
  # a polycube spline on CGAL's eight.off (genus 2), written as .psp into the build tree
  ms_add_data_example_test(example.polycube_spline eight.off polycube_spline "${_ms_meshes}/eight.off"
                           "${CMAKE_CURRENT_BINARY_DIR}/eight.psp")
  # a rounded L through the L polycube; CGAL's ellipsoid through its bounding box
  add_test(NAME example.polycube_given COMMAND polycube_given)
  ms_add_data_example_test(example.polycube_given_ellipsoid ellipsoid.off polycube_given "${_ms_meshes}/ellipsoid.off")
  # validate_mesh on one of CGAL's example meshes
  ms_add_data_example_test(example.validate_mesh elephant.off validate_mesh "${_ms_meshes}/elephant.off")
endif()
