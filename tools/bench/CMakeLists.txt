# SPDX-License-Identifier: MIT
# Benchmarks (Google Benchmark) and their runner, pks-bench-run (`make bench`). KDL is linked
# here only as the speed reference; nothing here is part of pks_core or pks_robots.

# The runner is a script copied to build/bin (configure_file re-runs CMake when it changes).
configure_file(pks-bench-run ${CMAKE_CURRENT_BINARY_DIR}/pks-bench-run COPYONLY)
file(COPY ${CMAKE_CURRENT_BINARY_DIR}/pks-bench-run DESTINATION ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
     FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                      WORLD_READ WORLD_EXECUTE)

if(PKS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  include(${CMAKE_SOURCE_DIR}/tests/kdl/KdlOracle.cmake)

  add_executable(pks-bench-kin bench_kinematics.cpp)
  target_compile_options(pks-bench-kin PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})
  target_compile_definitions(pks-bench-kin PRIVATE PKS_SHARED_DIR="${PKS_SHARED_DIR}")
  target_include_directories(pks-bench-kin SYSTEM PRIVATE ${PKS_KDL_INCLUDE_DIRS})
  target_link_libraries(pks-bench-kin PRIVATE pks_robots pks_core benchmark::benchmark
                                              ${PKS_KDL_LIBRARIES})
endif()
