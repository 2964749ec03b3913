# SPDX-License-Identifier: MIT
add_executable(pks-demo pks_demo.cpp)
target_compile_options(pks-demo PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})
target_link_libraries(pks-demo PRIVATE pks_core pks_robots)
