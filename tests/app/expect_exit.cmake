# Runs CLI with ARGS and fails unless it exits with EXPECT and prints a message on stderr.
execute_process(COMMAND ${CLI} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL EXPECT)
  message(FATAL_ERROR "'${ARGS}' exited ${rc}, expected ${EXPECT}\nstdout: ${out}\nstderr: ${err}")
endif()
if(err STREQUAL "")
  message(FATAL_ERROR "'${ARGS}' printed no error message")
endif()
message(STATUS "exit ${rc}: ${err}")
