# SPDX-License-Identifier: MIT
# tests/bag: the ROS bag reader (tools/bag) on the real recordings in ../shared/data/fetch-teleop.
find_package(BZip2 REQUIRED)

pks_add_test(NAME test_bag_reader SOURCES test_bag_reader.cpp LIBS pks_rosbag BZip2::BZip2)

# The recorded baseline command against J^+ u from our generated Fetch kinematics.
pks_add_test(NAME test_bag_baseline_fixture SOURCES test_bag_baseline_fixture.cpp
             LIBS pks_rosbag pks_core pks_robots)
# GCC 12 sees Eigen's scalar JacobiSVD path (EIGEN_DONT_VECTORIZE, from pks_core) as reading a
# maybe-uninitialised singular value: a false positive inside Eigen, not in this test.
target_compile_options(test_bag_baseline_fixture PRIVATE -Wno-maybe-uninitialized)

# pks-bag-dump as a user runs it: summary and JSON Lines.
add_test(NAME test_bag_dump_cli
         COMMAND ${CMAKE_COMMAND} -DDUMP=$<TARGET_FILE:pks-bag-dump>
                 -DBAG=${PKS_SHARED_DIR}/data/fetch-teleop/sample_bags_baseline.bag
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bag_dump.cmake)
set_tests_properties(test_bag_dump_cli PROPERTIES TIMEOUT 120)
