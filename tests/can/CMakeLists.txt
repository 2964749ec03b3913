# SPDX-License-Identifier: MIT
# tests/can: the CAN protocol (exhaustive), the controller's link through a fake port table
# (fault injection), and the tests on a real Linux kernel's virtual CAN (can_kernel).
include(${CMAKE_SOURCE_DIR}/port/UsePort.cmake)

pks_add_test(NAME test_can_protocol SOURCES test_can_protocol.cpp LIBS pks_can_protocol LABELS can)
pks_add_test(NAME test_can_link SOURCES test_can_link.cpp LIBS pks_can_link LABELS can)
pks_add_test(NAME test_can_no_malloc SOURCES test_can_no_malloc.cpp ../common/alloc_guard.c
             LIBS pks_can_link LABELS "can;no-asan")
# The freestanding CAN libraries reference no heap, exception or RTTI symbol.
add_test(NAME check_symbols_can
         COMMAND ${CMAKE_SOURCE_DIR}/tests/core/check_symbols.sh $<TARGET_FILE:pks_can_protocol>
                 $<TARGET_FILE:pks_can_link>)
set_tests_properties(check_symbols_can PROPERTIES LABELS can)
# The DBC is what port/make_dbc.py writes, and decodes every message as the document does
# (an independent Python implementation of docs/can-protocol.md).
add_test(NAME can_dbc_current COMMAND ${PKS_PYTHON} ${CMAKE_SOURCE_DIR}/port/make_dbc.py --check)
add_test(NAME can_decoder_selftest
         COMMAND ${PKS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/pks_can_decode.py selftest
                 --dbc ${CMAKE_SOURCE_DIR}/port/predikcs.dbc)
set_tests_properties(can_dbc_current can_decoder_selftest PROPERTIES LABELS can)

# qemu-boot.sh's accelerator probe and silent-guest stop, with fake qemus (a KVM that runs
# nothing, a guest that prints nothing): a few seconds, needs neither KVM nor a kernel.
add_test(NAME can_qemu_boot COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test-qemu-boot.sh)
set_tests_properties(can_qemu_boot PROPERTIES LABELS "can;no-asan" TIMEOUT 120)

# Runs only where a vcan exists (inside run-can-kernel-tests.sh), so it is built like a test
# but not registered on its own.
if(TARGET pks_port_socketcan)
  add_executable(test_socketcan test_socketcan.cpp ../common/alloc_guard.c)
  set_target_properties(test_socketcan PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_compile_options(test_socketcan PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})
  target_include_directories(test_socketcan PRIVATE ${CMOCKA_INCLUDE_DIR} ${CMAKE_SOURCE_DIR}/tests/common)
  target_link_libraries(test_socketcan PRIVATE pks_port_socketcan pks_can_link ${PKS_CMOCKA_LIB})

  # The scenarios on a real kernel: this host's vcan, or a Debian kernel under qemu. Not in the
  # sanitizer build (its programs would need the sanitizer runtimes in the initramfs, and are
  # the same code the release build runs).
  if(NOT PKS_SANITIZE)
    add_test(NAME can_kernel
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-can-kernel-tests.sh --build ${CMAKE_BINARY_DIR}
                     --source ${CMAKE_SOURCE_DIR} --shared ${PKS_SHARED_DIR})
    # TIMEOUT: qemu gets 420 s (a loaded machine; a silent guest is stopped far earlier); a
    # -march=native build first makes portable guest programs.
    set_tests_properties(can_kernel PROPERTIES LABELS "can;kernel;no-asan" TIMEOUT 900 RUN_SERIAL TRUE)
  endif()
endif()
