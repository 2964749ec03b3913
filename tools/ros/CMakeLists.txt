# SPDX-License-Identifier: MIT
# tools/ros: predikcs_node (the ROS 1 node around the C ABI), the arm simulator of its tests and
# demo, pks-ros-check, and the recording-to-twist-bag converter (docs/ros.md).
# Debian's ROS 1 packages (`tools/deps.sh ros`, installed by make test and make ros-demo) through
# their CMake configs; without them this folder is skipped and the rest of the build configures.
find_package(roscpp CONFIG QUIET)
find_package(sensor_msgs CONFIG QUIET)
find_package(geometry_msgs CONFIG QUIET)
find_package(diagnostic_msgs CONFIG QUIET)
if(NOT (roscpp_FOUND AND sensor_msgs_FOUND AND geometry_msgs_FOUND AND diagnostic_msgs_FOUND))
  message(STATUS "ROS 1 (roscpp, sensor/geometry/diagnostic_msgs) not found: tools/ros and tests/ros skipped (tools/deps.sh ros)")
  set(PKS_HAVE_ROS OFF CACHE INTERNAL "ROS 1 found")
  return()
endif()
set(PKS_HAVE_ROS ON CACHE INTERNAL "ROS 1 found")

# ROS's headers are not held to our warnings: SYSTEM includes.
add_library(pks_ros_deps INTERFACE)
target_include_directories(pks_ros_deps SYSTEM INTERFACE ${roscpp_INCLUDE_DIRS}
  ${sensor_msgs_INCLUDE_DIRS} ${geometry_msgs_INCLUDE_DIRS} ${diagnostic_msgs_INCLUDE_DIRS})
target_link_libraries(pks_ros_deps INTERFACE ${roscpp_LIBRARIES})

add_executable(predikcs_node predikcs_node.cpp)
target_link_libraries(predikcs_node PRIVATE predikcs pks_ros_deps)
target_compile_options(predikcs_node PRIVATE ${PKS_WARNINGS})

add_executable(pks_ros_arm_sim pks_ros_arm_sim.cpp)
target_link_libraries(pks_ros_arm_sim PRIVATE predikcs pks_ros_deps)
target_compile_options(pks_ros_arm_sim PRIVATE ${PKS_WARNINGS})

# No ROS in it: reads the bags with tools/bag's reader and runs pks-replay's controller adapter.
add_executable(pks-ros-check pks_ros_check.cpp)
target_link_libraries(pks-ros-check PRIVATE pks_study pks_rosbag predikcs)
target_compile_options(pks-ros-check PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})

# Scripts into bin/, and a ROS package folder (build/ros/predikcs_ros) so that roslaunch finds
# the node with ROS_PACKAGE_PATH=build/ros (no catkin workspace).
set(_pkg ${CMAKE_BINARY_DIR}/ros/predikcs_ros)
set(_outs)
foreach(_s pks-ros-twist-bag pks-ros-demo pks-ros-jitter pks_ros_graph.py)
  add_custom_command(OUTPUT ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${_s}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${_s} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${_s}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_s})
  list(APPEND _outs ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${_s})
endforeach()
add_custom_command(OUTPUT ${_pkg}/package.xml
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_pkg}/launch
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.xml ${_pkg}/package.xml
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/launch ${_pkg}/launch
  COMMAND ${CMAKE_COMMAND} -E create_symlink ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/predikcs_node ${_pkg}/predikcs_node
  COMMAND ${CMAKE_COMMAND} -E create_symlink ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/pks_ros_arm_sim ${_pkg}/pks_ros_arm_sim
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.xml ${CMAKE_CURRENT_SOURCE_DIR}/launch/fetch.launch
          ${CMAKE_CURRENT_SOURCE_DIR}/launch/fetch_predikcs.yaml)
add_custom_target(pks_ros_scripts ALL DEPENDS ${_outs} ${_pkg}/package.xml)
add_custom_target(pks_ros DEPENDS predikcs_node pks_ros_arm_sim pks-ros-check pks-bag-dump pks_ros_scripts)
