# SPDX-License-Identifier: MIT
# The AArch64 bit-identity test (cmake -P): builds the library and tests/arch/arch_hash.c for
# AArch64 Linux with Debian's cross compiler (tests/arch/aarch64, cmake/aarch64-linux-gnu.cmake)
# into WORK, runs it under qemu-user and compares its print with the host build's (HOST), line
# for line: the same configurations, the same outputs to the bit, on another instruction set
# (NEON lanes, AArch64's libm-free core math). A missing cross compiler or qemu-aarch64 is a
# failure, not a skip: make test installs both (tools/deps.sh test).
foreach(_v HOST SOURCE WORK)
  if(NOT DEFINED ${_v})
    message(FATAL_ERROR "run_aarch64.cmake: ${_v} is not set")
  endif()
endforeach()
find_program(_cxx aarch64-linux-gnu-g++)
find_program(_qemu qemu-aarch64)
if(NOT _cxx OR NOT _qemu)
  message(FATAL_ERROR "aarch64-linux-gnu-g++ or qemu-aarch64 not found: tools/deps.sh test installs "
                      "g++-aarch64-linux-gnu and qemu-user")
endif()

execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE}/tests/arch/aarch64 -B ${WORK}
                        -DCMAKE_TOOLCHAIN_FILE=${SOURCE}/cmake/aarch64-linux-gnu.cmake
                        -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the AArch64 build failed (${rc})")
endif()
include(ProcessorCount)
ProcessorCount(_n)
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK} -j ${_n} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the library for AArch64 failed (${rc}); cmake --build ${WORK} shows why")
endif()

execute_process(COMMAND ${HOST} RESULT_VARIABLE rc_h OUTPUT_VARIABLE out_h)
execute_process(COMMAND ${_qemu} ${WORK}/pks-arch-hash RESULT_VARIABLE rc_a OUTPUT_VARIABLE out_a
                TIMEOUT 600)
message(STATUS "host:\n${out_h}")
message(STATUS "AArch64 (qemu-user):\n${out_a}")
if(NOT rc_h EQUAL 0 OR NOT rc_a EQUAL 0)
  message(FATAL_ERROR "arch_hash failed: host ${rc_h}, AArch64 ${rc_a}")
endif()
# Compare the hashes (and labels); the rollout and lane-batch counts are printed for the reader.
string(REGEX REPLACE " rollouts +[0-9]+ lane batches +[0-9]+" "" cmp_h "${out_h}")
string(REGEX REPLACE " rollouts +[0-9]+ lane batches +[0-9]+" "" cmp_a "${out_a}")
string(REGEX MATCHALL "\n" _lines "${cmp_h}")
list(LENGTH _lines _count)
if(_count LESS 6)
  message(FATAL_ERROR "arch_hash printed ${_count} lines, expected 6")
endif()
if(NOT cmp_h STREQUAL cmp_a)
  message(FATAL_ERROR "AArch64 outputs differ from the host's")
endif()
# The lanes really ran on AArch64 (the desktop profile's PrediKCS): else the comparison would
# not cover them.
if(NOT out_a MATCHES "predikcs-long fetch desktop +rollouts +[0-9]+ lane batches +[1-9]")
  message(FATAL_ERROR "no lane batches on AArch64: the rollout lanes were not compared")
endif()
message(STATUS "AArch64 = host, bit for bit, ${_count} configurations")
