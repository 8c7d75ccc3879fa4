# Fuzz targets over the readers of untrusted input: the case file and the checkpoint.
#
# With TALUS_FUZZ (the `fuzz` preset, clang with libFuzzer) each target is a libFuzzer
# program; `make fuzz` runs each for a few seconds from the corpus in fuzz/corpus/. Without
# it (every other build) each target is linked with a replay driver, and ctest runs the
# corpus through it: the corpus is a regression test on any compiler.
set(TALUS_FUZZ_TARGETS fuzz_case fuzz_checkpoint)

foreach(t ${TALUS_FUZZ_TARGETS})
  if(TALUS_FUZZ)
    add_executable(${t} ${t}.cpp)
    target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${t} ${t}.cpp replay_main.cpp)
  endif()
  target_link_libraries(${t} PRIVATE talus_lib)
  target_compile_options(${t} PRIVATE ${TALUS_WARNINGS})
endforeach()

if(NOT TALUS_FUZZ)
  # Regenerates fuzz/corpus/checkpoint/ (after a change to the checkpoint layout).
  add_executable(make_checkpoint_seeds make_checkpoint_seeds.cpp)
  target_link_libraries(make_checkpoint_seeds PRIVATE talus_lib)
  target_compile_options(make_checkpoint_seeds PRIVATE ${TALUS_WARNINGS})
  if(TALUS_BUILD_TESTS)
    add_test(NAME fuzz.case_corpus COMMAND fuzz_case ${CMAKE_CURRENT_SOURCE_DIR}/corpus/case)
    add_test(NAME fuzz.checkpoint_corpus
      COMMAND fuzz_checkpoint ${CMAKE_CURRENT_SOURCE_DIR}/corpus/checkpoint)
  endif()
endif()
