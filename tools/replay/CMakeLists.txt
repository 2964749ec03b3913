# SPDX-License-Identifier: MIT
# tools/replay: pks-replay, real recordings through the study's controllers (docs/study.md).
# pks_study (tools/study) is added after this folder; CMake resolves the name at generation.
find_package(Threads REQUIRED)
add_library(pks_replay STATIC replay.cpp)
target_include_directories(pks_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pks_replay PUBLIC pks_study pks_rosbag)
target_compile_options(pks_replay PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})

add_executable(pks-replay pks_replay_main.cpp)
target_link_libraries(pks-replay PRIVATE pks_replay Threads::Threads)
target_compile_options(pks-replay PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})
