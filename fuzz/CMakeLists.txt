# SPDX-License-Identifier: MIT
# libFuzzer harnesses, one subfolder each (built only when PKS_FUZZ=ON with clang).
include(${CMAKE_SOURCE_DIR}/cmake/PksFuzz.cmake)
pks_add_subdirectories()
