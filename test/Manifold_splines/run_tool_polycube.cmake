# `manifold_splines polycube` on CGAL's joint.off (genus 2): exit 0, all outputs, 0 flipped triangles,
# and the written labels given back with --labels give the same polycube. A label file of the wrong
# length and an open mesh exit 1 and leave no output folder.
if(NOT MESHES OR NOT EXISTS "${MESHES}/joint.off")
  message("SKIPPED: CGAL example meshes not installed (apt-get install libcgal-demo)")
  return()
endif()
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
execute_process(COMMAND "${TOOL}" polycube "${MESHES}/joint.off" --output "${OUT}/a" --json "${OUT}/a.json"
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "polycube on joint.off should exit 0, got ${rc}:\n${err}")
endif()
foreach(f polycube.off polycube_map.ply labels.txt corners.ply preview.svg)
  if(NOT EXISTS "${OUT}/a/${f}")
    message(FATAL_ERROR "polycube did not write ${f}")
  endif()
endforeach()
file(READ "${OUT}/a.json" a)
string(JSON flipped GET "${a}" flipped_triangles)
string(JSON genus GET "${a}" genus)
string(JSON bijective GET "${a}" bijective)
string(JSON corners_a GET "${a}" corners)
string(JSON squares_a GET "${a}" polycube_squares)
if(NOT flipped EQUAL 0 OR NOT genus EQUAL 2 OR NOT bijective)
  message(FATAL_ERROR "joint.off: flipped ${flipped}, genus ${genus}, bijective ${bijective}")
endif()
# the labels written come back to the same polycube
execute_process(COMMAND "${TOOL}" polycube "${MESHES}/joint.off" --labels "${OUT}/a/labels.txt" --json "${OUT}/b.json"
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "polycube --labels (its own labels) should exit 0, got ${rc}:\n${err}")
endif()
file(READ "${OUT}/b.json" b)
string(JSON corners_b GET "${b}" corners)
string(JSON squares_b GET "${b}" polycube_squares)
string(JSON route GET "${b}" route)
if(NOT corners_a STREQUAL corners_b OR NOT squares_a EQUAL squares_b OR NOT route STREQUAL "labels")
  message(FATAL_ERROR "labels round trip: corners ${corners_a} / ${corners_b}, squares ${squares_a} / ${squares_b}, route ${route}")
endif()
# a label file of the wrong length: exit 1, no output folder
file(WRITE "${OUT}/short.txt" "0\n1\n2\n")
execute_process(COMMAND "${TOOL}" polycube "${MESHES}/joint.off" --labels "${OUT}/short.txt" --output "${OUT}/c"
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR EXISTS "${OUT}/c" OR NOT err MATCHES "labels for a mesh of")
  message(FATAL_ERROR "short label file: exit ${rc} (want 1), folder exists: ${OUT}/c\n${err}")
endif()
# an open mesh: exit 1, no output folder
if(EXISTS "${MESHES}/mech-holes-shark.off")
  execute_process(COMMAND "${TOOL}" polycube "${MESHES}/mech-holes-shark.off" --output "${OUT}/d"
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 1 OR EXISTS "${OUT}/d" OR NOT err MATCHES "closed surface")
    message(FATAL_ERROR "open mesh: exit ${rc} (want 1)\n${err}")
  endif()
endif()
# the sphere route: CGAL's sphere.off through cube_quad.off (6 quads) with 4 landmarks (the sphere's
# vertices farthest out towards corners 0, 2, 6, 7 of the cube): exit 0, P's 6 faces and 8 corners
if(EXISTS "${MESHES}/sphere.off" AND EXISTS "${MESHES}/cube_quad.off")
  file(WRITE "${OUT}/landmarks.txt" "# sphere vertex, cube vertex\n76 0\n28 2\n40 6\n83 7\n")
  execute_process(COMMAND "${TOOL}" polycube "${MESHES}/sphere.off" --polycube "${MESHES}/cube_quad.off"
                          --landmarks "${OUT}/landmarks.txt" --output "${OUT}/e" --json "${OUT}/e.json"
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "polycube --polycube cube_quad.off should exit 0, got ${rc}:\n${err}")
  endif()
  file(READ "${OUT}/e.json" e)
  string(JSON route GET "${e}" route)
  string(JSON bijective GET "${e}" bijective)
  string(JSON faces_e GET "${e}" polycube_faces)
  string(JSON corners_e GET "${e}" corners)
  string(JSON k3 GET "${corners_e}" 3)
  if(NOT route STREQUAL "sphere" OR NOT bijective OR NOT faces_e EQUAL 6 OR NOT k3 EQUAL 8)
    message(FATAL_ERROR "sphere route: route ${route}, bijective ${bijective}, faces ${faces_e}, corners ${corners_e}")
  endif()
  # a landmark of P out of range: exit 1, no output folder
  file(WRITE "${OUT}/bad_landmarks.txt" "76 0\n28 2\n40 60\n")
  execute_process(COMMAND "${TOOL}" polycube "${MESHES}/sphere.off" --polycube "${MESHES}/cube_quad.off"
                          --landmarks "${OUT}/bad_landmarks.txt" --output "${OUT}/f"
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 1 OR EXISTS "${OUT}/f" OR NOT err MATCHES "out of range")
    message(FATAL_ERROR "bad landmark: exit ${rc} (want 1)\n${err}")
  endif()
endif()
