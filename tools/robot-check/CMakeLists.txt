# SPDX-License-Identifier: MIT
# pks-robot-check: a URDF chain's tip pose and Jacobian from the generated code, for comparison
# with other kinematics libraries. A Python script with this checkout's absolute paths baked in,
# copied into build/bin/.
set(PKS_URDF2CPP ${CMAKE_SOURCE_DIR}/robots/urdf2cpp.py)
set(PKS_CORE_INCLUDE ${CMAKE_SOURCE_DIR}/core/include)
set(PKS_ROBOT_CHECK_DRIVER ${CMAKE_CURRENT_SOURCE_DIR}/driver.cpp)
configure_file(pks-robot-check.in ${CMAKE_CURRENT_BINARY_DIR}/pks-robot-check @ONLY)
file(COPY ${CMAKE_CURRENT_BINARY_DIR}/pks-robot-check
     DESTINATION ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
     FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                      WORLD_READ WORLD_EXECUTE)
