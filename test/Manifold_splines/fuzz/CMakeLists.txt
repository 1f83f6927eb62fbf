# Fuzz harnesses of the readers (OFF, PLY, OBJ, STL, per-vertex field, .msp, .psp) and of the fit pipeline on
# tiny meshes. Two uses:
# - in the test suite (any compiler): `fuzz_replay` runs every file of each seed corpus
#   (corpus/<harness>/) through its harness; ctest entries fuzz_replay.<harness>;
# - with MANIFOLD_SPLINES_BUILD_FUZZERS=ON (clang only, a build folder of its own, see
#   scripts/fuzz.sh): one libFuzzer executable fuzz_<harness> per harness, built with
#   -fsanitize=fuzzer,address,undefined.
# Added from test/Manifold_splines and, for the fuzzers, from the top level: configure once.
if(TARGET ms_fuzz_harnesses OR TARGET fuzz_replay)
  return()
endif()
set(MS_FUZZ_HARNESSES off ply obj stl field msp psp pipeline)
set(MS_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

if(MANIFOLD_SPLINES_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MANIFOLD_SPLINES_BUILD_FUZZERS needs clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
  endif()
  # UBSan stays recoverable so that ubsan_suppressions.txt (a defect of CGAL itself) can apply;
  # scripts/fuzz.sh sets halt_on_error=1, so every other report stops the fuzzer
  set(_ms_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer -g -O1)
  # the harnesses, compiled once; assertions on (a failed CGAL or Eigen assertion is a finding)
  add_library(ms_fuzz_harnesses OBJECT fuzz_harnesses.cpp)
  target_link_libraries(ms_fuzz_harnesses PUBLIC ms_project_options)
  target_compile_options(ms_fuzz_harnesses PUBLIC ${_ms_fuzz_flags} -UNDEBUG)
  target_link_options(ms_fuzz_harnesses PUBLIC -fsanitize=fuzzer,address,undefined)
  foreach(h ${MS_FUZZ_HARNESSES})
    add_executable(fuzz_${h} fuzz_target.cpp $<TARGET_OBJECTS:ms_fuzz_harnesses>)
    target_link_libraries(fuzz_${h} PRIVATE ms_fuzz_harnesses)
    target_compile_definitions(fuzz_${h} PRIVATE MS_FUZZ_FUNCTION=ms_fuzz_${h})
  endforeach()
  return()
endif()

# Replay of the seed corpora, as ordinary tests.
add_executable(fuzz_replay fuzz_replay.cpp)
target_link_libraries(fuzz_replay PRIVATE ms_project_options)
target_compile_options(fuzz_replay PRIVATE -UNDEBUG)
foreach(h ${MS_FUZZ_HARNESSES})
  add_test(NAME fuzz_replay.${h} COMMAND fuzz_replay ${h} --expect ${CMAKE_CURRENT_SOURCE_DIR}/expected_refusals.tsv
           ${MS_FUZZ_CORPUS}/${h})
  set_tests_properties(fuzz_replay.${h} PROPERTIES LABELS fuzz)
endforeach()

# With clang, one short libFuzzer run of the OFF reader as well (60 s at most, from the seeds).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(fuzz_short_off fuzz_target.cpp fuzz_harnesses.cpp)
  target_link_libraries(fuzz_short_off PRIVATE ms_project_options)
  target_compile_options(fuzz_short_off PRIVATE -fsanitize=fuzzer,address,undefined -UNDEBUG)
  target_link_options(fuzz_short_off PRIVATE -fsanitize=fuzzer,address,undefined)
  target_compile_definitions(fuzz_short_off PRIVATE MS_FUZZ_FUNCTION=ms_fuzz_off)
  # new inputs go to the first folder (in the build tree), never to the committed seeds
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fuzz_short_corpus)
  add_test(NAME fuzz_short.off COMMAND $<TARGET_FILE:fuzz_short_off> -max_total_time=60 -timeout=10
           -rss_limit_mb=2048 -malloc_limit_mb=512 ${CMAKE_CURRENT_BINARY_DIR}/fuzz_short_corpus ${MS_FUZZ_CORPUS}/off)
  set_tests_properties(fuzz_short.off PROPERTIES LABELS fuzz ENVIRONMENT
    "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:suppressions=${CMAKE_CURRENT_SOURCE_DIR}/ubsan_suppressions.txt")
endif()
