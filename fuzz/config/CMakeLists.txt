# SPDX-License-Identifier: MIT
# fuzz_config: configuration and initialisation of the C ABI (fuzz_config.c).
pks_add_fuzzer(NAME fuzz_config SOURCES fuzz_config.c LIBS predikcs pks_config_table
               CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus SECONDS ${PKS_FUZZ_SECONDS})
if(TARGET fuzz_config)
  target_include_directories(fuzz_config PRIVATE ${CMAKE_SOURCE_DIR}/fuzz/common
                                                 ${CMAKE_SOURCE_DIR}/tests/capi)
  set_target_properties(fuzz_config PROPERTIES C_STANDARD 11 C_EXTENSIONS OFF)  # _Alignas
endif()
