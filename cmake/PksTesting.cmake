# SPDX-License-Identifier: MIT
# pks_add_test(NAME name SOURCES ... [LIBS ...] [ARGS ...] [LABELS ...] [TIMEOUT s])
#
# One CMocka test binary, built into build/tests/ and registered with CTest. Every test binary
# links CMocka; C and C++ sources are both fine (CMocka is a C library).
find_package(cmocka REQUIRED CONFIG)
if(TARGET cmocka::cmocka)
  set(PKS_CMOCKA_LIB cmocka::cmocka)
else()
  set(PKS_CMOCKA_LIB ${CMOCKA_LIBRARIES})
endif()

function(pks_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;ARGS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_compile_options(${T_NAME} PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})
  target_compile_definitions(${T_NAME} PRIVATE PKS_SHARED_DIR="${PKS_SHARED_DIR}"
                                               PKS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_include_directories(${T_NAME} PRIVATE ${CMOCKA_INCLUDE_DIR} ${CMAKE_SOURCE_DIR}/tests/common)
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} ${PKS_CMOCKA_LIB})
  add_test(NAME ${T_NAME} COMMAND ${T_NAME} ${T_ARGS})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set_tests_properties(${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}")
endfunction()
