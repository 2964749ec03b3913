# SPDX-License-Identifier: MIT
# Another instruction set, the same bits: arch_hash (the same closed loops through the C ABI)
# built for this host and for AArch64 (run under qemu-user), compared line for line
# (run_aarch64.cmake). Not in the sanitizer build: the cross build is not instrumented.
add_executable(pks-arch-hash arch_hash.c)
target_link_libraries(pks-arch-hash PRIVATE predikcs)
target_compile_options(pks-arch-hash PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})
if(NOT PKS_SANITIZE AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME arch_aarch64_bits
           COMMAND ${CMAKE_COMMAND} -DHOST=$<TARGET_FILE:pks-arch-hash> -DSOURCE=${CMAKE_SOURCE_DIR}
                   -DWORK=${CMAKE_BINARY_DIR}/aarch64 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_aarch64.cmake)
  set_tests_properties(arch_aarch64_bits PROPERTIES LABELS "arch;no-asan" TIMEOUT 1500)
endif()
