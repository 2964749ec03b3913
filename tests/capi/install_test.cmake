# SPDX-License-Identifier: MIT
# `cmake --install` of the build into WORK/prefix, then two out-of-tree builds of
# CONSUMER/main.c against that prefix only: one with find_package(predikcs) (CONSUMER's
# CMakeLists.txt), one with pkg-config and the C compiler alone (proving a C link needs nothing
# but -lpredikcs -lm). Each program runs 1,000 cycles. cmake -P script; see tests/capi.
file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("$ ${ARGN}\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}")
  endif()
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})
foreach(f include/predikcs.h lib/libpredikcs.a lib/cmake/predikcs/predikcsConfig.cmake
          lib/cmake/predikcs/predikcsConfigVersion.cmake lib/pkgconfig/predikcs.pc)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
# Only the one public header: nothing of core/ or Eigen reaches a user.
file(GLOB_RECURSE headers RELATIVE ${prefix} ${prefix}/*.h ${prefix}/*.hpp)
if(NOT headers STREQUAL "include/predikcs.h")
  message(FATAL_ERROR "installed headers: ${headers}")
endif()

# 1. CMake package.
run(${CMAKE_COMMAND} -S ${CONSUMER} -B ${WORK}/cmake-consumer -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_C_COMPILER=${CC} "-DCMAKE_C_FLAGS=${CFLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${CFLAGS}" -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK}/cmake-consumer)
run(${WORK}/cmake-consumer/consumer)

# 2. pkg-config, plain C compiler.
find_program(PKG_CONFIG pkg-config REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
execute_process(COMMAND ${PKG_CONFIG} --cflags --libs predikcs OUTPUT_VARIABLE pc RESULT_VARIABLE rc
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkg-config does not find predikcs")
endif()
message("pkg-config --cflags --libs predikcs: ${pc}")
separate_arguments(pc UNIX_COMMAND "${pc}")
separate_arguments(cflags UNIX_COMMAND "${CFLAGS}")
run(${CC} -std=c99 -Wall -Wextra -pedantic -Werror ${cflags} ${CONSUMER}/main.c ${pc}
    -o ${WORK}/pc-consumer)
run(${WORK}/pc-consumer)
