# SPDX-License-Identifier: MIT
# Runs one libFuzzer harness for SECONDS (or RUNS executions, if given and reached first) over a
# working copy of SEED_CORPUS (cmake -P script).
# Fails on any crash, sanitizer report or leak; prints libFuzzer's final statistics, which
# include the number of executions and executions per second.
#
# Nothing here may depend on the machine that wrote it:
#  - clang 14's (and GCC 12's) sanitizer runtimes cannot place their shadow memory when the
#    kernel randomises mmap with more than 28 bits (vm.mmap_rnd_bits = 32 on some kernels and
#    CI runners): a sanitized program then loops on "AddressSanitizer:DEADLYSIGNAL" until it is
#    killed (google/sanitizers#1614, llvm-project#57653). There the fuzzer runs with address
#    space randomisation off (setarch -R, util-linux), which the message says;
#  - a fuzzer that hangs (in its start-up, or an input that never returns beyond libFuzzer's own
#    -timeout) is stopped SECONDS + 60 s after it started, with a message, not by CTest.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
if(SEED_CORPUS AND EXISTS ${SEED_CORPUS})
  file(GLOB _seeds ${SEED_CORPUS}/*)
  if(_seeds)
    file(COPY ${_seeds} DESTINATION ${WORK})
  endif()
endif()

set(_prefix)
set(_rnd_bits 0)
if(EXISTS /proc/sys/vm/mmap_rnd_bits)
  file(READ /proc/sys/vm/mmap_rnd_bits _rnd_bits)
  string(STRIP "${_rnd_bits}" _rnd_bits)
endif()
if(DEFINED ENV{PKS_MMAP_RND_BITS})  # for a test of this path on a machine with 28 bits
  set(_rnd_bits $ENV{PKS_MMAP_RND_BITS})
endif()
if(_rnd_bits GREATER 28)
  find_program(_setarch setarch)
  execute_process(COMMAND uname -m OUTPUT_VARIABLE _arch OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(_setarch)
    execute_process(COMMAND ${_setarch} ${_arch} -R true RESULT_VARIABLE _rc)
  endif()
  if(_setarch AND _rc EQUAL 0)
    set(_prefix ${_setarch} ${_arch} -R)
    message(STATUS "vm.mmap_rnd_bits is ${_rnd_bits} (> 28, more than this sanitizer runtime "
                   "can map around): the fuzzer runs with ASLR off (setarch -R)")
  else()
    message(WARNING "vm.mmap_rnd_bits is ${_rnd_bits} (> 28) and setarch -R is not available: "
                    "the sanitizer runtime may loop on DEADLYSIGNAL (sysctl vm.mmap_rnd_bits=28 "
                    "helps)")
  endif()
endif()

math(EXPR _limit "${SECONDS} + 60")
set(_runs)
if(RUNS GREATER 0)  # a campaign of a number of executions, SECONDS its upper bound
  set(_runs -runs=${RUNS})
endif()
# RNG_SEED (PKS_FUZZ_SEED) is fixed, so that a run can be repeated: the same binary, corpus and
# seed give the same inputs in the same order (how many of them fit in SECONDS depends on the
# machine).
execute_process(COMMAND ${_prefix} ${FUZZER} -seed=${RNG_SEED} -max_total_time=${SECONDS} ${_runs}
                        -print_final_stats=1
                        -artifact_prefix=${WORK}/ ${WORK}
                RESULT_VARIABLE rc TIMEOUT ${_limit})
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fuzzer ${FUZZER} failed (exit ${rc}; a timeout means it ran ${_limit} s "
                      "for a ${SECONDS} s run); artifacts in ${WORK}")
endif()
