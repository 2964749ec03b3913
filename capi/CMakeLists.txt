# SPDX-License-Identifier: MIT
# predikcs: the product. One static library holding the C ABI (capi/src) with the core and the
# generated robots merged in, so that a user links one archive (and libm); capi/include/predikcs.h
# is the only header on a user's include path. Compiled like core/: no exceptions, no RTTI.
file(GLOB PKS_CAPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

# CPU variants (predikcs.h "CPU variants", capi/src/cpu_variant.hpp, docs/design.md): on x86-64
# the C ABI, the core and the robots are compiled again for x86-64-v3 (AVX2) and x86-64-v4
# (AVX-512), each into one relocatable object whose symbols are all local but its dispatch
# table (ld -r dissolves the COMDAT groups, objcopy makes every other symbol local), so that no
# inline function or template instantiation compiled for AVX-512 can replace the baseline's at
# link time. The baseline picks one per controller at pks_init (cpuid).
set(_pks_variants_default OFF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND NOT CMAKE_CROSSCOMPILING AND
   NOT PKS_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(_pks_variants_default ON)
endif()
option(PKS_CPU_VARIANTS "Compile the AVX2 and AVX-512 variants, chosen at run time (x86-64)"
       ${_pks_variants_default})
set(PKS_VARIANT_OBJECTS "")
set(PKS_VARIANT_DEFS "")
if(PKS_CPU_VARIANTS)
  find_program(PKS_LD NAMES ld.bfd ld REQUIRED)
  find_program(PKS_OBJCOPY NAMES objcopy REQUIRED)
  file(GLOB _pks_robot_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/robots/generated/*.cpp)
  set(_pks_variant_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/predikcs.cpp
                           ${CMAKE_SOURCE_DIR}/core/src/kinematics.cpp ${_pks_robot_sources})
  foreach(_v IN ITEMS avx2 avx512)
    if(_v STREQUAL "avx2")
      set(_march x86-64-v3)
      set(_extra "")
      set(_id 2)
    else()
      # Loops the compiler vectorises itself (sincos_n over the batch's angles) in 512-bit
      # registers too, as -march=native does on an AVX-512 CPU (generic tuning prefers 256).
      set(_march x86-64-v4)
      set(_extra -mprefer-vector-width=512)
      set(_id 3)
    endif()
    add_library(pks_variant_${_v}_objs OBJECT ${_pks_variant_sources})
    target_include_directories(pks_variant_${_v}_objs PRIVATE
      ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src
      ${CMAKE_CURRENT_SOURCE_DIR}/config
      $<TARGET_PROPERTY:pks_core,INTERFACE_INCLUDE_DIRECTORIES>
      $<TARGET_PROPERTY:pks_robots,INTERFACE_INCLUDE_DIRECTORIES>
      $<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>)
    target_compile_definitions(pks_variant_${_v}_objs PRIVATE EIGEN_MPL2_ONLY EIGEN_NO_MALLOC
      EIGEN_DONT_VECTORIZE PKS_VARIANT_ID=${_id} PKS_VARIANT_TABLE=pks_variant_${_v})
    target_compile_options(pks_variant_${_v}_objs PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS}
      ${PKS_FREESTANDING_FLAGS} -march=${_march} ${_extra} -fvisibility=hidden -fvisibility-inlines-hidden
      $<$<CXX_COMPILER_ID:GNU>:-fno-gnu-unique>)  # unique symbols could not be made local
    set(_obj ${CMAKE_CURRENT_BINARY_DIR}/pks_variant_${_v}.o)
    add_custom_command(OUTPUT ${_obj}
      COMMAND ${PKS_LD} -r --force-group-allocation $<TARGET_OBJECTS:pks_variant_${_v}_objs>
              -o ${_obj}.tmp
      COMMAND ${PKS_OBJCOPY} --keep-global-symbol=pks_variant_${_v} ${_obj}.tmp ${_obj}
      COMMAND ${CMAKE_COMMAND} -E remove ${_obj}.tmp
      DEPENDS pks_variant_${_v}_objs $<TARGET_OBJECTS:pks_variant_${_v}_objs>
      COMMAND_EXPAND_LISTS VERBATIM
      COMMENT "CPU variant ${_v} (${_march}): one object, only pks_variant_${_v} global")
    set_source_files_properties(${_obj} PROPERTIES EXTERNAL_OBJECT TRUE GENERATED TRUE)
    list(APPEND PKS_VARIANT_OBJECTS ${_obj})
  endforeach()
  set(PKS_VARIANT_DEFS PKS_DISPATCHER=1 PKS_HAVE_AVX2 PKS_HAVE_AVX512)
endif()
set(PKS_VARIANT_OBJECTS "${PKS_VARIANT_OBJECTS}" CACHE INTERNAL "the CPU variants' objects")

add_library(predikcs STATIC ${PKS_CAPI_SOURCES} ${PKS_VARIANT_OBJECTS}
            $<TARGET_OBJECTS:pks_core> $<TARGET_OBJECTS:pks_robots>)
add_library(predikcs::predikcs ALIAS predikcs)
target_include_directories(predikcs PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# The core's headers (and Eigen's) are needed to compile capi/src only: taken from the targets'
# properties instead of linking them, so that nothing of them reaches a user's build.
target_include_directories(predikcs PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/config
  $<TARGET_PROPERTY:pks_core,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:pks_robots,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>)
# EIGEN_DONT_VECTORIZE as in pks_core: the host build then equals the Cortex-M build bit for bit.
target_compile_definitions(predikcs PRIVATE EIGEN_MPL2_ONLY EIGEN_NO_MALLOC EIGEN_DONT_VECTORIZE
                           ${PKS_VARIANT_DEFS})
target_compile_options(predikcs PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS} ${PKS_FREESTANDING_FLAGS})
add_dependencies(predikcs pks_core pks_robots)
# The merged objects call libm (sin, cos, exp, ...) and nothing of the C++ runtime, so a C
# program links the archive with the C compiler (tests/capi/install checks that).
target_link_libraries(predikcs INTERFACE m)

# The configuration table (capi/config/pks_config_table.h): one row per range-checked field of
# pks_config_t, read by pks_init's validation and by the programs that must agree with it (the
# fuzzer, the study, the tuner, the documentation check). Not installed: a user's contract is
# predikcs.h alone.
add_library(pks_config_table INTERFACE)
target_include_directories(pks_config_table INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/config)
target_link_libraries(pks_config_table INTERFACE predikcs)

# The header's version is the package's: a mismatch with project() would install a package
# that lies about its contents.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/predikcs.h _pks_ver REGEX "^#define PKS_VERSION_(MAJOR|MINOR|PATCH) ")
string(REGEX REPLACE ".*MAJOR ([0-9]+).*" "\\1" _maj "${_pks_ver}")
string(REGEX REPLACE ".*MINOR ([0-9]+).*" "\\1" _min "${_pks_ver}")
string(REGEX REPLACE ".*PATCH ([0-9]+).*" "\\1" _pat "${_pks_ver}")
set(PKS_CAPI_VERSION "${_maj}.${_min}.${_pat}" CACHE INTERNAL "version of predikcs.h")
if(NOT PKS_CAPI_VERSION STREQUAL PROJECT_VERSION)
  message(FATAL_ERROR "predikcs.h says version ${PKS_CAPI_VERSION}, CMakeLists.txt project() says ${PROJECT_VERSION}")
endif()

include(${CMAKE_SOURCE_DIR}/cmake/PksInstall.cmake)
