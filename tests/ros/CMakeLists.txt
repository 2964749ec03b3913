# SPDX-License-Identifier: MIT
# ROS 1 tests (docs/ros.md): a real roscore on a free port of 127.0.0.1, predikcs_node, the arm
# simulator, rospy / rostopic / rosbag / roslaunch clients. Debian's ROS Python modules import
# only under /usr/bin/python3. Without ROS at configure time (which make test rules out: it
# installs `tools/deps.sh ros` first) they cannot be built, and one test that fails says so: a
# tree without them must not pass as if they had run.
if(NOT PKS_HAVE_ROS)
  add_test(NAME ros_unavailable
           COMMAND sh -c "echo 'ROS 1 (roscpp and the message packages) was not found when this tree was configured, so the ROS tests were not built: tools/deps.sh ros, then configure again' >&2; exit 1")
  set_tests_properties(ros_unavailable PROPERTIES LABELS "ros")
  return()
endif()
set(_d ${CMAKE_CURRENT_SOURCE_DIR})
set(_bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
# Two presets (the tree search and the authors' PrediKCS) also run in the ASan+UBSan tree, with
# the sanitized node, simulator and checker (leaks checked at the node's exit); the rest and the
# other ROS tests only in the release tree (no-asan), to keep make test's time.
foreach(_preset min_norm damped gradient_projection predikct predikcs_short predikcs_long predikcs_on_robot)
  add_test(NAME ros_node_${_preset} COMMAND ${PKS_PYTHON} ${_d}/test_ros_node.py ${_bin} ${_preset})
  if(_preset STREQUAL "predikct" OR _preset STREQUAL "predikcs_on_robot")
    set_tests_properties(ros_node_${_preset} PROPERTIES LABELS "ros" TIMEOUT 180)
  else()
    set_tests_properties(ros_node_${_preset} PROPERTIES LABELS "ros;no-asan" TIMEOUT 120)
  endif()
endforeach()
foreach(_rec sample_bags_baseline sample_bags_predikct)
  add_test(NAME ros_replay_${_rec}
           COMMAND ${PKS_PYTHON} ${_d}/test_ros_replay.py ${_bin} ${PKS_SHARED_DIR}/data/fetch-teleop/${_rec}.bag)
  set_tests_properties(ros_replay_${_rec} PROPERTIES LABELS "ros;no-asan" TIMEOUT 120)
endforeach()
add_test(NAME ros_authors_params COMMAND ${PKS_PYTHON} ${_d}/test_ros_authors_params.py ${_bin} ${CMAKE_BINARY_DIR}/ros)
set_tests_properties(ros_authors_params PROPERTIES LABELS "ros;no-asan" TIMEOUT 120)
add_test(NAME ros_bag_oracle COMMAND ${PKS_PYTHON} ${_d}/test_ros_bag_oracle.py ${_bin} ${PKS_SHARED_DIR}/data/fetch-teleop)
set_tests_properties(ros_bag_oracle PROPERTIES LABELS "ros;no-asan" TIMEOUT 120)
