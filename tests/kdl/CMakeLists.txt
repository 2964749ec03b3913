# SPDX-License-Identifier: MIT
# Generated kinematics against an independent implementation (KDL, from the same URDFs read at
# run time from PKS_SHARED_DIR), and finite-difference checks of the analytic derivatives.
include(${CMAKE_CURRENT_SOURCE_DIR}/KdlOracle.cmake)

# tests/robots/fixtures/mixed.urdf through the generator, into this folder's build tree (its own
# copy: tests/robots generates the same fixture for its own test binary).
set(PKS_KDL_FIXTURE_GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(PKS_KDL_FIXTURE_URDF ${CMAKE_SOURCE_DIR}/tests/robots/fixtures/mixed.urdf)
add_custom_command(
  OUTPUT ${PKS_KDL_FIXTURE_GEN}/pks_robots/mixed_fixture.hpp ${PKS_KDL_FIXTURE_GEN}/mixed_fixture.cpp
  COMMAND ${PKS_PYTHON} ${CMAKE_SOURCE_DIR}/robots/urdf2cpp.py
          --urdf ${PKS_KDL_FIXTURE_URDF} --root world --tip tcp
          --name mixed_fixture --out-dir ${PKS_KDL_FIXTURE_GEN}
          --source-label tests/robots/fixtures/mixed.urdf
  DEPENDS ${CMAKE_SOURCE_DIR}/robots/urdf2cpp.py ${PKS_KDL_FIXTURE_URDF}
  COMMENT "urdf2cpp: tests/robots/fixtures/mixed.urdf (for test_kdl_oracle)"
  VERBATIM)

pks_add_test(NAME test_kdl_oracle
  SOURCES test_kdl_oracle.cpp ${PKS_KDL_FIXTURE_GEN}/mixed_fixture.cpp
  LIBS pks_robots pks_core ${PKS_KDL_LIBRARIES}
  LABELS kinematics kdl
  TIMEOUT 300)
target_include_directories(test_kdl_oracle PRIVATE ${PKS_KDL_FIXTURE_GEN})
target_include_directories(test_kdl_oracle SYSTEM PRIVATE ${PKS_KDL_INCLUDE_DIRS})
