# SPDX-License-Identifier: MIT
# The firmware build: core/, the generated robots and capi/ compiled for a Cortex-M7 with the
# embedded warning set, linked with the closed-loop scenario into a test firmware for qemu's
# mps2-an500. A separate CMake project (it needs the cross toolchain); `make embedded` drives it:
#   cmake -S embedded -B build/embedded -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake
cmake_minimum_required(VERSION 3.16)
project(predikcs_embedded LANGUAGES C CXX)

if(NOT CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "embedded/ is the firmware build: configure it with -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -O2 rather than CMake's -O3: the usual firmware trade of speed against flash.
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

get_filename_component(PKS_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# The issue's flags for core/ and capi/, on top of the project's own; the FP flags make the
# arithmetic the host's, bit for bit (no FMA contraction, sqrt as an instruction).
set(PKS_EMBEDDED_WARNINGS -Wall -Wextra -Werror -Wshadow -Wpedantic -Wconversion -Wdouble-promotion)
set(PKS_EMBEDDED_FP_FLAGS -ffp-contract=off -fno-math-errno)
set(PKS_EMBEDDED_LIB_FLAGS -fno-exceptions -fno-rtti
    -ffunction-sections -fdata-sections
    # Per-function stack frames (.su) and the call graph (.ci) for the report.
    -fstack-usage -fcallgraph-info=su)

# The library as a firmware user gets it: capi/ with core/ and the robots, one archive.
file(GLOB PKS_MCU_SOURCES CONFIGURE_DEPENDS
     ${PKS_ROOT}/core/src/*.cpp ${PKS_ROOT}/robots/generated/*.cpp ${PKS_ROOT}/capi/src/*.cpp)
add_library(predikcs_mcu STATIC ${PKS_MCU_SOURCES})
target_include_directories(predikcs_mcu PUBLIC ${PKS_ROOT}/capi/include)
target_include_directories(predikcs_mcu PRIVATE ${PKS_ROOT}/core/include ${PKS_ROOT}/robots/generated)
target_link_libraries(predikcs_mcu PRIVATE Eigen3::Eigen)
target_compile_definitions(predikcs_mcu PRIVATE EIGEN_MPL2_ONLY EIGEN_NO_MALLOC)
target_compile_options(predikcs_mcu PRIVATE ${PKS_EMBEDDED_WARNINGS} ${PKS_EMBEDDED_FP_FLAGS}
                       ${PKS_EMBEDDED_LIB_FLAGS})

# The test firmware. The scenario uses the library through predikcs.h; it takes the simulated
# arm (pks::plant_step_closed) from core/'s headers.
set(PKS_FW_LD ${CMAKE_CURRENT_SOURCE_DIR}/firmware/mps2-an500.ld)
add_executable(pks-firmware
  firmware/startup.c firmware/semihost.c firmware/main.cpp scenario/scenario.cpp)
# Linked by the C driver: the firmware needs no C++ runtime library (and Debian ships none for
# this target, only its headers).
set_target_properties(pks-firmware PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${PKS_FW_LD}
                      LINKER_LANGUAGE C)
target_include_directories(pks-firmware PRIVATE firmware scenario ${PKS_ROOT}/core/include)
target_link_libraries(pks-firmware PRIVATE predikcs_mcu Eigen3::Eigen)
target_compile_definitions(pks-firmware PRIVATE EIGEN_MPL2_ONLY EIGEN_NO_MALLOC)
target_compile_options(pks-firmware PRIVATE ${PKS_EMBEDDED_WARNINGS} ${PKS_EMBEDDED_FP_FLAGS}
                       $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>
                       -ffunction-sections -fdata-sections)
target_link_options(pks-firmware PRIVATE -T${PKS_FW_LD} -Wl,--gc-sections
                    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/pks-firmware.map -Wl,--print-memory-usage)
target_link_libraries(pks-firmware PRIVATE m)
# The no-allocation rule, on the linked firmware: the build fails when any allocation,
# exception or RTTI symbol is defined or referenced.
add_custom_command(TARGET pks-firmware POST_BUILD
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_elf_symbols.sh ${CMAKE_NM} $<TARGET_FILE:pks-firmware>
  VERBATIM)

# A firmware that allocates: embedded/run.py checks that the symbol check refuses it.
add_executable(pks-fixture-malloc firmware/startup.c firmware/semihost.c firmware/fixture_malloc.c)
set_target_properties(pks-fixture-malloc PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${PKS_FW_LD})
target_include_directories(pks-fixture-malloc PRIVATE firmware)
target_link_options(pks-fixture-malloc PRIVATE -T${PKS_FW_LD} -Wl,--gc-sections)
