# Runs CLI with ARGS and fails unless it exits with EXPECT and prints a message on stderr. On a wrong exit
# status the output is not echoed (a PASS_REGULAR_EXPRESSION would otherwise match it and pass the test):
# it is kept in LOG, or printed with its letters masked when no LOG is given.
execute_process(COMMAND ${CLI} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL EXPECT)
  if(DEFINED LOG)
    file(WRITE "${LOG}" "exit ${rc}\nstdout:\n${out}\nstderr:\n${err}")
    message(FATAL_ERROR "exited ${rc}, expected ${EXPECT} (output in ${LOG})")
  endif()
  string(REGEX REPLACE "[A-Za-z]" "*" masked "${err}")
  message(FATAL_ERROR "exited ${rc}, expected ${EXPECT}; stderr, letters masked: ${masked}")
endif()
if(err STREQUAL "")
  message(FATAL_ERROR "'${ARGS}' printed no error message")
endif()
message(STATUS "exit ${rc}: ${err}")
