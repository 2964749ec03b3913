# SPDX-License-Identifier: MIT
# tools/tune: offline reward-weight tuning (pks-tune, docs/tuning.md). Offline code: it
# allocates and throws, and it links Ceres, which must never reach core/ or capi/.
# libceres-dev: `tools/deps.sh study` (part of `make deps`).
find_package(Ceres REQUIRED)
find_package(Threads REQUIRED)

add_library(pks_tune STATIC src/tune.cpp)
target_include_directories(pks_tune PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_SOURCE_DIR}/capi/include)
target_link_libraries(pks_tune PUBLIC pks_study PRIVATE Ceres::ceres Threads::Threads)
target_compile_options(pks_tune PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})

add_executable(pks-tune src/pks_tune_main.cpp)
target_link_libraries(pks-tune PRIVATE pks_tune)
target_compile_options(pks-tune PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})
