# Runs COMPILER with ARGS (a comma-separated list) and passes only if it fails with output
# matching the regular expression EXPECT (the reason the layering gives, not some other error;
# GCC and Clang word a missing header differently).
string(REPLACE "," ";" ARGS "${ARGS}")
execute_process(COMMAND ${COMPILER} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "compiled, but should not have: ${ARGS}")
endif()
string(REGEX MATCH "${EXPECT}" hit "${out}${err}")
if(NOT hit)
  message(FATAL_ERROR "failed without '${EXPECT}':\n${out}${err}")
endif()
message("refused as expected: ${hit}")
