# Fuzz targets of every input path (docs/verification.md "Robustness"). Each target
# tests/fuzz/fuzz_<name>.cpp defines LLVMFuzzerTestOneInput and is built
#  - always as fuzz_<name>_replay (replay_main.cpp), whose ctest
#    fuzz_regression_<name> runs every file of corpus/<name>/ — the seeds and
#    every input that ever crashed — so the default suite keeps them fixed;
#  - with -DAMT_FUZZ=ON (clang) as the libFuzzer binary fuzz_<name>, whose
#    ctest fuzz_smoke_<name> (label fuzz) fuzzes for AMT_FUZZ_SMOKE_SECONDS.
set(AMT_FUZZ_TARGETS parameters scenario data_csv sweep_grid cli)
set(AMT_FUZZ_SMOKE_SECONDS 30 CACHE STRING "Seconds of each fuzz_smoke_<name> test")

foreach(name ${AMT_FUZZ_TARGETS})
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  add_executable(fuzz_${name}_replay ${src} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
  set(targets fuzz_${name}_replay)
  if(AMT_FUZZ)
    add_executable(fuzz_${name} ${src})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    list(APPEND targets fuzz_${name})
  endif()
  foreach(t ${targets})
    target_link_libraries(${t} PRIVATE amt_apps)  # the libraries and the amtsim program (fuzz_cli)
    set_target_properties(${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endforeach()
  add_test(NAME fuzz_regression_${name}
           COMMAND fuzz_${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz_regression_${name} PROPERTIES LABELS unit TIMEOUT 300)
  if(AMT_FUZZ)
    # Fuzz a scratch copy of the corpus, so the smoke run never edits the tree.
    add_test(NAME fuzz_smoke_${name}
             COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                     ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:fuzz_${name}>
                     -DCORPUS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                     -DWORK=${CMAKE_BINARY_DIR}/fuzz/work_${name} -DSECONDS=${AMT_FUZZ_SMOKE_SECONDS}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_smoke.cmake)
    set_tests_properties(fuzz_smoke_${name} PROPERTIES LABELS fuzz TIMEOUT 900)
  endif()
endforeach()
