# SPDX-License-Identifier: MIT
# tools/study: the simulated teleoperation study (pks-study, docs/study.md). Offline code: it
# allocates and throws, and it links Ceres (for the IK-target baseline and the reachability
# check), which must never reach core/ or capi/.
# libceres-dev: `tools/deps.sh study` (part of `make deps`).
find_package(Ceres REQUIRED)
find_package(Threads REQUIRED)

add_library(pks_study STATIC
  src/scenario.cpp
  src/metrics.cpp
  src/operator.cpp
  src/core_adapter.cpp
  src/ik.cpp
  src/ik_target.cpp
  src/closed_loop.cpp
  src/sim.cpp
  src/prediction.cpp
)
target_include_directories(pks_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The library itself, through its C ABI (src/core_adapter.cpp; pks_reward_parse for `weights`).
# Its keys are the configuration table's (capi/config/pks_config_table.h).
target_link_libraries(pks_study PUBLIC pks_core pks_robots predikcs PRIVATE pks_config_table Ceres::ceres
                      Threads::Threads)
target_compile_options(pks_study PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})

add_executable(pks-study src/pks_study_main.cpp)
target_link_libraries(pks-study PRIVATE pks_study)
target_compile_options(pks-study PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})

# The analysis (statistics, tables, figures): Debian's python3 with numpy, scipy, matplotlib.
add_custom_command(
  OUTPUT ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/pks-study-report
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/pks-study-report
          ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/pks-study-report
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pks-study-report
  COMMENT "pks-study-report -> bin/")
add_custom_target(pks-study-report ALL DEPENDS ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/pks-study-report)
add_dependencies(pks-study pks-study-report)
