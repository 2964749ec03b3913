# SPDX-License-Identifier: MIT
# The host side of the embedded check (embedded/, `make embedded`): the scenario's host twins,
# the qemu instruction-counting plugin, and the CTest test that builds the Cortex-M7 firmware,
# runs it in qemu and compares its output with the host's bit for bit.
# Only in the plain build: the sanitizer and fuzz builds would instrument the plugin that qemu
# loads, and the check does not get stronger under a sanitizer.
if(PKS_SANITIZE OR PKS_FUZZ)
  return()
endif()

set(PKS_EMB ${CMAKE_SOURCE_DIR}/embedded)
set(PKS_EMB_LIB_SOURCES)
file(GLOB PKS_EMB_LIB_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/core/src/*.cpp ${CMAKE_SOURCE_DIR}/robots/generated/*.cpp
     ${CMAKE_SOURCE_DIR}/capi/src/*.cpp)

# pks-embedded-host: the scenario on the library exactly as the host build makes it.
add_executable(pks-embedded-host ${PKS_EMB}/host/main.cpp ${PKS_EMB}/scenario/scenario.cpp)
target_include_directories(pks-embedded-host PRIVATE ${PKS_EMB}/scenario)
target_link_libraries(pks-embedded-host PRIVATE predikcs pks_core)
target_compile_options(pks-embedded-host PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS} -Wconversion -Wdouble-promotion)

# pks-embedded-host-scalar: the same, on the library's sources rebuilt with Eigen's explicit
# vectorization off. The Cortex-M7 has no SIMD for doubles, so Eigen takes its scalar paths
# there; on x86-64 its SSE2 paths sum dot products and small matrix products in another order,
# which changes results in the last bits. This twin is what the firmware must equal bit for bit.
add_library(pks_embedded_scalar STATIC ${PKS_EMB_LIB_SOURCES})
target_include_directories(pks_embedded_scalar PUBLIC ${CMAKE_SOURCE_DIR}/capi/include
                           ${CMAKE_SOURCE_DIR}/core/include ${CMAKE_SOURCE_DIR}/robots/generated)
target_link_libraries(pks_embedded_scalar PUBLIC Eigen3::Eigen)
target_compile_definitions(pks_embedded_scalar PUBLIC EIGEN_MPL2_ONLY EIGEN_DONT_VECTORIZE
                           PRIVATE EIGEN_NO_MALLOC)
target_compile_options(pks_embedded_scalar PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS} ${PKS_FREESTANDING_FLAGS})
add_executable(pks-embedded-host-scalar ${PKS_EMB}/host/main.cpp ${PKS_EMB}/scenario/scenario.cpp)
target_include_directories(pks-embedded-host-scalar PRIVATE ${PKS_EMB}/scenario)
target_link_libraries(pks-embedded-host-scalar PRIVATE pks_embedded_scalar)
target_compile_options(pks-embedded-host-scalar PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS} -Wconversion -Wdouble-promotion)

# The qemu TCG plugin that counts instructions between the firmware's marker functions.
add_library(pks_qemu_icount MODULE ${PKS_EMB}/qemu/icount.c)
set_target_properties(pks_qemu_icount PROPERTIES PREFIX "" OUTPUT_NAME pks-qemu-icount
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib C_VISIBILITY_PRESET hidden)
target_compile_options(pks_qemu_icount PRIVATE ${PKS_WARNINGS})

# Builds the firmware (build/embedded, the cross toolchain from tools/deps.sh embedded), checks
# its symbols, runs it in qemu and compares with both twins; fails on any difference from the
# scalar twin and on a missed memory, stack or fast-path goal (mcu profile, PrediKCS; the fast
# path at most 10,000 instructions with the long-horizon preset, 12,000 with the recommended
# preset's executor on; stack at most 4 KiB). A few minutes, most of it compiling the library
# for the target.
add_test(NAME embedded_firmware
         COMMAND ${PKS_PYTHON} ${PKS_EMB}/run.py --build ${CMAKE_BINARY_DIR}/embedded
                 --host-bin ${CMAKE_BINARY_DIR}/bin --plugin $<TARGET_FILE:pks_qemu_icount>
                 --jobs 2 --check-goals)
set_tests_properties(embedded_firmware PROPERTIES TIMEOUT 900 LABELS "embedded;no-asan")

# run.py's qemu watchdog with fakes (a silent program, one that hangs after its first line):
# stopped early with a message. A few seconds, no firmware needed.
add_test(NAME embedded_run_watchdog COMMAND ${PKS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_run_watchdog.py)
set_tests_properties(embedded_run_watchdog PROPERTIES TIMEOUT 60 LABELS "embedded;no-asan")
