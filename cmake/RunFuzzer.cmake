# Runs one libFuzzer harness for SECONDS over a working copy of SEED_CORPUS (cmake -P script).
# Fails on any crash, sanitizer report or leak; prints libFuzzer's final statistics, which
# include the number of executions and executions per second.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
if(SEED_CORPUS AND EXISTS ${SEED_CORPUS})
  file(GLOB _seeds ${SEED_CORPUS}/*)
  if(_seeds)
    file(COPY ${_seeds} DESTINATION ${WORK})
  endif()
endif()
execute_process(COMMAND ${FUZZER} -max_total_time=${SECONDS} -print_final_stats=1
                        -artifact_prefix=${WORK}/ ${WORK}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fuzzer ${FUZZER} failed (exit ${rc}); artifacts in ${WORK}")
endif()
