# SPDX-License-Identifier: MIT
# fuzz_capi: random call sequences over every entry point of the C ABI (fuzz_capi.c).
pks_add_fuzzer(NAME fuzz_capi SOURCES fuzz_capi.c LIBS predikcs
               CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus SECONDS ${PKS_FUZZ_SECONDS})
if(TARGET fuzz_capi)
  target_include_directories(fuzz_capi PRIVATE ${CMAKE_SOURCE_DIR}/fuzz/common
                                               ${CMAKE_SOURCE_DIR}/tests/capi)
  set_target_properties(fuzz_capi PROPERTIES C_STANDARD 11 C_EXTENSIONS OFF)  # _Alignas
endif()
