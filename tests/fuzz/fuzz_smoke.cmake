# One smoke run of a libFuzzer target on a scratch copy of its corpus:
#   cmake -DFUZZER=... -DCORPUS=... -DWORK=... -DSECONDS=... -P fuzz_smoke.cmake
# A finding leaves the reproducer in WORK/artifacts/ and fails the test;
# copy it into tests/fuzz/corpus/<name>/ once fixed.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/corpus ${WORK}/artifacts)
file(GLOB seeds ${CORPUS}/*)
file(COPY ${seeds} DESTINATION ${WORK}/corpus)
execute_process(COMMAND ${FUZZER} ${WORK}/corpus -max_total_time=${SECONDS} -timeout=20 -rss_limit_mb=4096
                        -max_len=16384 -close_fd_mask=3 -print_final_stats=1
                        -artifact_prefix=${WORK}/artifacts/
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FUZZER}: finding (exit ${rc}); reproducer in ${WORK}/artifacts/")
endif()
