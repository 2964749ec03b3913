# SPDX-License-Identifier: MIT
# pks_robots: the generated robots (robots/generated/, written by robots/regen.py from
# robots/robots.txt and committed). The build never runs the generator, so a checkout builds
# without Python; tests/robots/ checks that the committed files are what the generator writes.
file(GLOB PKS_ROBOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/generated/*.cpp)
add_library(pks_robots STATIC ${PKS_ROBOT_SOURCES})
target_include_directories(pks_robots PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/generated
                                             ${CMAKE_SOURCE_DIR}/core/include)
target_compile_options(pks_robots PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS} ${PKS_FREESTANDING_FLAGS})
