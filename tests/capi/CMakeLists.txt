# SPDX-License-Identifier: MIT
# Black-box tests of the C ABI: C99 programs that include predikcs.h and nothing of core/, and
# link the `predikcs` library as a user would.

pks_add_test(NAME test_capi SOURCES test_capi.c LIBS predikcs)
# A caller's nullspace target (pks_set_nullspace_target / pks_clear_nullspace_target).
pks_add_test(NAME test_capi_nullspace_target SOURCES test_capi_nullspace_target.c LIBS predikcs
             TIMEOUT 300)

# The configuration table (capi/config/pks_config_table.h) row by row against pks_init, and
# pks_config_fit_profile.
pks_add_test(NAME test_capi_config_table SOURCES test_capi_config_table.c LIBS pks_config_table)
# docs/c-api.md's parameter list is the table's (tools/config-doc; `make config-doc` rewrites it).
add_test(NAME capi_doc_config_table
         COMMAND pks-config-doc --check ${CMAKE_SOURCE_DIR}/docs/c-api.md)

# 100,000 randomized cycles in the release build; the sanitizer build runs 10,000 (the same
# paths, ten times slower per cycle).
if(PKS_SANITIZE)
  set(PKS_CAPI_CYCLES 10000)
else()
  set(PKS_CAPI_CYCLES 100000)
endif()
pks_add_test(NAME test_capi_random SOURCES test_capi_random.c LIBS predikcs
             ARGS ${PKS_CAPI_CYCLES} 20261213 TIMEOUT 1500)

# Every CPU variant this machine runs against the baseline, bit for bit (predikcs.h "CPU variants").
pks_add_test(NAME test_capi_variants SOURCES test_capi_variants.c LIBS predikcs TIMEOUT 900)
# Each variant's object exports its table only (capi/CMakeLists.txt), and the check can fail.
foreach(_obj IN LISTS PKS_VARIANT_OBJECTS)
  get_filename_component(_name ${_obj} NAME_WE)
  add_test(NAME check_symbols_${_name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_variant_symbols.sh ${_obj} ${_name})
endforeach()
if(PKS_VARIANT_OBJECTS)
  add_test(NAME check_variant_symbols_detects_code
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_variant_symbols.sh
                   $<TARGET_OBJECTS:pks_fixture_global> pks_variant_none)
  set_tests_properties(check_variant_symbols_detects_code PROPERTIES
                       PASS_REGULAR_EXPRESSION "defines global code")
endif()

# Every entry point with allocation trapped (the guard owns malloc: not under ASan).
pks_add_test(NAME test_capi_no_malloc SOURCES test_capi_no_malloc.c ../common/alloc_guard.c
             LIBS predikcs LABELS no-asan)

# The 100 Hz loop of docs/c-api.md, compiled and run for 200 cycles (2 s of wall time)...
add_executable(capi_example_loop example_loop.c)
set_target_properties(capi_example_loop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests
                                                   C_STANDARD 11 C_EXTENSIONS OFF)
target_compile_options(capi_example_loop PRIVATE ${PKS_WARNINGS})
target_link_libraries(capi_example_loop PRIVATE predikcs)
add_test(NAME capi_example_loop COMMAND capi_example_loop 200)
# ...and it is the file the documentation shows, verbatim.
add_test(NAME capi_doc_example
         COMMAND ${CMAKE_COMMAND} -DDOC=${CMAKE_SOURCE_DIR}/docs/c-api.md
                 -DEXAMPLE=${CMAKE_CURRENT_SOURCE_DIR}/example_loop.c
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_example.cmake)

# The header alone: strict C99 and C++ (98 and 17), with the compilers of this build.
set(_hdr_flags -Wall -Wextra -pedantic -Werror -Wconversion -Wsign-conversion -Wdouble-promotion
               -Wshadow -Wstrict-prototypes -fsyntax-only -I${CMAKE_SOURCE_DIR}/capi/include)
add_test(NAME capi_header_c99
         COMMAND ${CMAKE_C_COMPILER} -std=c99 ${_hdr_flags} ${CMAKE_CURRENT_SOURCE_DIR}/header_only.c)
set(_hdr_flags_cxx -Wall -Wextra -pedantic -Werror -Wconversion -Wsign-conversion -Wshadow
                   -fsyntax-only -I${CMAKE_SOURCE_DIR}/capi/include -x c++)
add_test(NAME capi_header_cxx98
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++98 ${_hdr_flags_cxx} ${CMAKE_CURRENT_SOURCE_DIR}/header_only.c)
add_test(NAME capi_header_cxx17
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 ${_hdr_flags_cxx} ${CMAKE_CURRENT_SOURCE_DIR}/header_only.c)
# The exact command of the issue, with gcc whatever this build's compiler is.
find_program(PKS_GCC gcc)
if(PKS_GCC)
  add_test(NAME capi_header_gcc_c99
           COMMAND ${PKS_GCC} -std=c99 -Wall -Wextra -pedantic -Werror -fsyntax-only
                   -I${CMAKE_SOURCE_DIR}/capi/include ${CMAKE_CURRENT_SOURCE_DIR}/header_only.c)
endif()

# No heap, exception or RTTI symbol in the library a user links; no mutable global state.
add_test(NAME check_symbols_predikcs
         COMMAND ${CMAKE_SOURCE_DIR}/tests/core/check_symbols.sh $<TARGET_FILE:predikcs>)
# (Not in the sanitizer build, whose instrumentation adds its own globals to every object.)
if(NOT PKS_SANITIZE)
  add_test(NAME check_no_globals_predikcs
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_no_globals.sh $<TARGET_FILE:predikcs>)
endif()
add_library(pks_fixture_global STATIC fixture_global.c)
add_test(NAME check_no_globals_detects_global
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_no_globals.sh $<TARGET_FILE:pks_fixture_global>)
set_tests_properties(check_no_globals_detects_global PROPERTIES
                     PASS_REGULAR_EXPRESSION "writable data:[\r\n ]+[^\r\n]*fixture_global")

# `make install` into a prefix inside the build tree, then two out-of-tree C programs built
# against the installed copy only (find_package and pkg-config), each running 1,000 cycles.
if(PKS_SANITIZE)
  set(_consumer_flags "-fsanitize=address,undefined -fno-sanitize-recover=all")
else()
  set(_consumer_flags "")
endif()
add_test(NAME capi_install
         COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR}
                 -DWORK=${CMAKE_BINARY_DIR}/install-test
                 -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/install
                 -DCC=${CMAKE_C_COMPILER} "-DCFLAGS=${_consumer_flags}"
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(capi_install PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
