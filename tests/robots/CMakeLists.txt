# SPDX-License-Identifier: MIT
# Tests of the URDF -> C++ generator and the generated robots (robots/).

# The mixed.urdf fixture is generated at build time, so test_robots also checks that the
# generator's output compiles warning-free for paths the real robots do not take.
set(PKS_FIXTURE_GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${PKS_FIXTURE_GEN}/pks_robots/mixed_fixture.hpp ${PKS_FIXTURE_GEN}/mixed_fixture.cpp
  COMMAND ${PKS_PYTHON} ${CMAKE_SOURCE_DIR}/robots/urdf2cpp.py
          --urdf ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/mixed.urdf --root world --tip tcp
          --name mixed_fixture --out-dir ${PKS_FIXTURE_GEN}
          --source-label tests/robots/fixtures/mixed.urdf
  DEPENDS ${CMAKE_SOURCE_DIR}/robots/urdf2cpp.py ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/mixed.urdf
  COMMENT "urdf2cpp: tests/robots/fixtures/mixed.urdf"
  VERBATIM)

pks_add_test(NAME test_robots
             SOURCES test_robots.cpp ${PKS_FIXTURE_GEN}/mixed_fixture.cpp
             LIBS pks_robots Eigen3::Eigen)
target_include_directories(test_robots PRIVATE ${PKS_FIXTURE_GEN})

# The committed robots/generated/ is byte for byte what robots/regen.py writes ...
add_test(NAME robots_regen_matches
         COMMAND ${PKS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_regen.py ${CMAKE_SOURCE_DIR}
                 ${PKS_SHARED_DIR} ${CMAKE_CURRENT_BINARY_DIR}/regen-check)
# ... and the comparison notices a one-byte edit.
add_test(NAME robots_regen_detects_edit
         COMMAND ${PKS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_regen.py ${CMAKE_SOURCE_DIR}
                 ${PKS_SHARED_DIR} ${CMAKE_CURRENT_BINARY_DIR}/regen-tamper --tamper)

add_test(NAME urdf2cpp_refusals
         COMMAND ${PKS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_refusals.py
                 ${CMAKE_SOURCE_DIR}/robots/urdf2cpp.py ${CMAKE_CURRENT_SOURCE_DIR}/bad
                 ${CMAKE_CURRENT_BINARY_DIR}/refusals)

add_test(NAME pks_robot_check
         COMMAND ${PKS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_robot_check.py
                 ${CMAKE_BINARY_DIR}/bin/pks-robot-check ${PKS_SHARED_DIR}/robots/fetch/fetch.urdf
                 ${CMAKE_CURRENT_BINARY_DIR}/robot-check)

set_tests_properties(robots_regen_matches robots_regen_detects_edit urdf2cpp_refusals pks_robot_check
                     PROPERTIES TIMEOUT 300 LABELS "robots")
