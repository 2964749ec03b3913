# SPDX-License-Identifier: MIT
# Warnings that cannot depend on the machine: the translation units whose code depends on the
# target CPU, compiled (only) for the CPUs users build on, with GCC and clang, under -Werror
# (tests/build/march_matrix.py). In the release x86-64 build; it reads compile_commands.json.
# Every source file carries its licence (tests/build/check_spdx.py), in every tree.
add_test(NAME check_spdx COMMAND ${PKS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_spdx.py
                                 ${CMAKE_SOURCE_DIR})
if(PKS_SANITIZE OR PKS_FUZZ OR NOT CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  return()
endif()
find_program(PKS_MATRIX_GXX NAMES g++ REQUIRED)
find_program(PKS_MATRIX_CLANGXX NAMES clang++ REQUIRED)  # tools/deps.sh test installs it
set(_m ${CMAKE_CURRENT_SOURCE_DIR}/march_matrix.py)
# Split so that ctest -j runs them side by side; each is a few compilations of ~30 s.
add_test(NAME march_gcc_generic COMMAND ${PKS_PYTHON} ${_m} ${CMAKE_BINARY_DIR} ${PKS_MATRIX_GXX}
         x86-64 x86-64-v2 x86-64-v3)
add_test(NAME march_gcc_avx512 COMMAND ${PKS_PYTHON} ${_m} ${CMAKE_BINARY_DIR} ${PKS_MATRIX_GXX}
         x86-64-v4 icelake-server sapphirerapids)
add_test(NAME march_gcc_client COMMAND ${PKS_PYTHON} ${_m} ${CMAKE_BINARY_DIR} ${PKS_MATRIX_GXX}
         alderlake znver3 znver4)
add_test(NAME march_clang COMMAND ${PKS_PYTHON} ${_m} ${CMAKE_BINARY_DIR} ${PKS_MATRIX_CLANGXX}
         x86-64 x86-64-v4)
set_tests_properties(march_gcc_generic march_gcc_avx512 march_gcc_client march_clang PROPERTIES
                     LABELS march TIMEOUT 1200)
