# SPDX-License-Identifier: MIT
# pks_add_fuzzer(NAME name SOURCES ... [LIBS ...] [CORPUS dir] [SECONDS s])
#
# A libFuzzer harness (clang, -fsanitize=fuzzer,address,undefined), built only in the fuzz
# build (PKS_FUZZ=ON, compiler clang; the Makefile's `make fuzz` and `make test` make that build
# in build/clang-fuzz). It is registered with CTest (label `fuzz`) to run for SECONDS (default 60) over
# a copy of its committed seed corpus, so the committed corpus is never written to.
# `make fuzz FUZZ_SECONDS=N` runs every harness for N seconds; FUZZ_RUNS=M (PKS_FUZZ_RUNS) stops
# each after M executions if that comes first; FUZZ_JOBS=J runs J of them at once (ctest -j).
function(pks_add_fuzzer)
  cmake_parse_arguments(F "" "NAME;CORPUS;SECONDS" "SOURCES;LIBS" ${ARGN})
  if(NOT PKS_FUZZ)
    return()
  endif()
  if(NOT F_SECONDS)
    set(F_SECONDS 60)
  endif()
  add_executable(${F_NAME} ${F_SOURCES})
  set_target_properties(${F_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzzers)
  target_compile_options(${F_NAME} PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS} -fsanitize=fuzzer)
  target_link_options(${F_NAME} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${F_NAME} PRIVATE ${F_LIBS})
  set(_work ${CMAKE_BINARY_DIR}/fuzz-corpus/${F_NAME})
  add_test(NAME ${F_NAME}
           COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${F_NAME}> -DSEED_CORPUS=${F_CORPUS}
                   -DWORK=${_work} -DSECONDS=${F_SECONDS} -DRUNS=${PKS_FUZZ_RUNS}
                   -DRNG_SEED=${PKS_FUZZ_SEED}
                   -P ${CMAKE_SOURCE_DIR}/cmake/RunFuzzer.cmake)
  math(EXPR _timeout "${F_SECONDS} + 120")
  set_tests_properties(${F_NAME} PROPERTIES LABELS fuzz TIMEOUT ${_timeout})
endfunction()
