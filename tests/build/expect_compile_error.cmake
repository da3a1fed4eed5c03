# Runs COMPILER with ARGS (a comma-separated list) and passes only if it fails with EXPECT in
# its output (the reason the layering gives, not some other error).
string(REPLACE "," ";" ARGS "${ARGS}")
execute_process(COMMAND ${COMPILER} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "compiled, but should not have: ${ARGS}")
endif()
string(FIND "${out}${err}" "${EXPECT}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "failed without '${EXPECT}':\n${out}${err}")
endif()
message("refused as expected: ${EXPECT}")
