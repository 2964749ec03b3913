# SPDX-License-Identifier: MIT
# CMake toolchain file: bare-metal Arm Cortex-M with Debian's gcc-arm-none-eabi and newlib
# (tools/deps.sh embedded installs them). Used by the firmware build in embedded/:
#   cmake -S embedded -B build/embedded -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake
# The CPU defaults to the Cortex-M7 with its double-precision FPU (qemu's mps2-an500); the core
# computes in double, which a single-precision FPU (Cortex-M4F) would emulate in software.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
# No executable can be linked before the firmware's own start-up code and linker script exist.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(PKS_ARM_CPU_FLAGS "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb"
    CACHE STRING "Arm CPU and FPU flags of the firmware build")
set(CMAKE_C_FLAGS_INIT "${PKS_ARM_CPU_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${PKS_ARM_CPU_FLAGS}")
set(CMAKE_ASM_FLAGS_INIT "${PKS_ARM_CPU_FLAGS}")
# newlib-nano: the small C library; nothing of it that allocates is linked (checked).
set(CMAKE_EXE_LINKER_FLAGS_INIT "${PKS_ARM_CPU_FLAGS} --specs=nano.specs -nostartfiles")

find_program(CMAKE_SIZE arm-none-eabi-size REQUIRED)
find_program(CMAKE_NM arm-none-eabi-nm REQUIRED)
find_program(CMAKE_OBJDUMP arm-none-eabi-objdump REQUIRED)

# Programs run on the host; Eigen (header-only) is the host's.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
