# SPDX-License-Identifier: MIT
# core/: the engine. No OS header, no allocation, no exceptions, no RTTI (checked by
# tests/core/check_symbols.sh on the built objects and by tests/core/test_no_malloc).
add_library(pks_core STATIC
  src/kinematics.cpp
  src/instantiate.cpp
)
target_include_directories(pks_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pks_core PUBLIC Eigen3::Eigen)
# EIGEN_NO_MALLOC turns any heap use inside Eigen into an assertion failure in debug builds; the
# link check catches it in release builds.
target_compile_definitions(pks_core PRIVATE EIGEN_NO_MALLOC)
# EIGEN_DONT_VECTORIZE: Eigen's SSE2 kernels sum products and norms in another order than its
# scalar code, which is what a Cortex-M runs; without it the host and the target differ in the
# last bits (docs/embedded.md). The hot loops are hand-written and unaffected; alignment (and so
# the ABI) is unchanged.
target_compile_definitions(pks_core PUBLIC EIGEN_MPL2_ONLY EIGEN_DONT_VECTORIZE)
target_compile_options(pks_core PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS} ${PKS_FREESTANDING_FLAGS})
