# SPDX-License-Identifier: MIT
# The library (capi/ with core/ and the robots) and tests/arch/arch_hash.c built for AArch64 Linux:
# a separate CMake project (it needs the cross toolchain), driven by tests/arch/run_aarch64.cmake.
# The library's own flags as the host build sets them (CMakeLists.txt, capi/CMakeLists.txt):
# no FMA contraction (GCC contracts a*b+c into an FMA on AArch64 by default, which would change
# the bits), sqrt as an instruction, no exceptions or RTTI, -Werror on the project's warnings.
cmake_minimum_required(VERSION 3.16)
project(predikcs_aarch64 LANGUAGES C CXX)

if(NOT CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "tests/arch/aarch64 is the AArch64 build: configure it with -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

get_filename_component(PKS_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../../.." ABSOLUTE)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

set(PKS_WARNINGS -Wall -Wextra -Wshadow -Wpedantic -Werror -Wno-psabi)
set(PKS_FP_FLAGS -ffp-contract=off -fno-math-errno)
file(GLOB PKS_SOURCES CONFIGURE_DEPENDS
     ${PKS_ROOT}/core/src/*.cpp ${PKS_ROOT}/robots/generated/*.cpp ${PKS_ROOT}/capi/src/*.cpp)
add_library(predikcs_aarch64 STATIC ${PKS_SOURCES})
target_include_directories(predikcs_aarch64 PUBLIC ${PKS_ROOT}/capi/include)
target_include_directories(predikcs_aarch64 PRIVATE ${PKS_ROOT}/core/include ${PKS_ROOT}/robots/generated)
target_link_libraries(predikcs_aarch64 PRIVATE Eigen3::Eigen)
target_compile_definitions(predikcs_aarch64 PRIVATE EIGEN_MPL2_ONLY EIGEN_NO_MALLOC EIGEN_DONT_VECTORIZE)
target_compile_options(predikcs_aarch64 PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS} -fno-exceptions -fno-rtti)

add_executable(pks-arch-hash ${PKS_ROOT}/tests/arch/arch_hash.c)
target_link_libraries(pks-arch-hash PRIVATE predikcs_aarch64 m)
target_compile_options(pks-arch-hash PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS})
# A static program: qemu-user then needs no target loader or libraries at run time.
target_link_options(pks-arch-hash PRIVATE -static)
set_target_properties(pks-arch-hash PROPERTIES LINKER_LANGUAGE CXX)
