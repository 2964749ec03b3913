# SPDX-License-Identifier: MIT
# tools/bag: ROS 1 bag reader (pks_rosbag) and the pks-bag-dump program. Offline code: it may
# allocate and throw, so it never links into core/ or capi/.
find_package(BZip2 REQUIRED)

add_library(pks_rosbag STATIC
  src/rosbag.cpp
  src/teleop.cpp
)
target_include_directories(pks_rosbag PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pks_rosbag PRIVATE BZip2::BZip2)
target_compile_options(pks_rosbag PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})

add_executable(pks-bag-dump src/pks_bag_dump.cpp)
target_link_libraries(pks-bag-dump PRIVATE pks_rosbag)
target_compile_options(pks-bag-dump PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})
