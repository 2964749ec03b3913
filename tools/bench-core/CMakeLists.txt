# SPDX-License-Identifier: MIT
# pks-bench-core: controller benchmarks (fast path, search throughput, PrediKCT, anytime curve).
add_executable(pks-bench-core bench_core.cpp)
target_compile_options(pks-bench-core PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})
target_link_libraries(pks-bench-core PRIVATE predikcs pks_core pks_robots)
# configure_file makes CMake re-run (and re-copy) when the script changes.
configure_file(pks-bench-core-run ${CMAKE_CURRENT_BINARY_DIR}/pks-bench-core-run COPYONLY)
file(COPY ${CMAKE_CURRENT_BINARY_DIR}/pks-bench-core-run DESTINATION ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
     FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                      WORLD_READ WORLD_EXECUTE)
# pks-bench-deadline: a timed pks_step's units per call and overshoot, idle and under load (C ABI).
add_executable(pks-bench-deadline bench_deadline.c)
set_target_properties(pks-bench-deadline PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(pks-bench-deadline PRIVATE ${PKS_WARNINGS})
target_link_libraries(pks-bench-deadline PRIVATE predikcs m)
# pks-count-insns: instructions per address between two SIGUSR1 of a program, by single-stepping
# it (pks-bench-core --count; tools/bench-core/profile_lanes.py --count). Linux on x86-64/AArch64.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|aarch64|arm64)$")
  add_executable(pks-count-insns count_insns.c)
  set_target_properties(pks-count-insns PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
  target_compile_options(pks-count-insns PRIVATE ${PKS_WARNINGS})
endif()
