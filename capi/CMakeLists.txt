# predikcs: the product. One static library holding the C ABI (capi/src) with the core and the
# generated robots merged in, so that a user links one archive (and libm); capi/include/predikcs.h
# is the only header on a user's include path. Compiled like core/: no exceptions, no RTTI.
file(GLOB PKS_CAPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(predikcs STATIC ${PKS_CAPI_SOURCES}
            $<TARGET_OBJECTS:pks_core> $<TARGET_OBJECTS:pks_robots>)
add_library(predikcs::predikcs ALIAS predikcs)
target_include_directories(predikcs PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# The core's headers (and Eigen's) are needed to compile capi/src only: taken from the targets'
# properties instead of linking them, so that nothing of them reaches a user's build.
target_include_directories(predikcs PRIVATE
  $<TARGET_PROPERTY:pks_core,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:pks_robots,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>)
# EIGEN_DONT_VECTORIZE as in pks_core: the host build then equals the Cortex-M build bit for bit.
target_compile_definitions(predikcs PRIVATE EIGEN_MPL2_ONLY EIGEN_NO_MALLOC EIGEN_DONT_VECTORIZE)
target_compile_options(predikcs PRIVATE ${PKS_WARNINGS} ${PKS_FP_FLAGS} ${PKS_FREESTANDING_FLAGS})
add_dependencies(predikcs pks_core pks_robots)
# The merged objects call libm (sin, cos, exp, ...) and nothing of the C++ runtime, so a C
# program links the archive with the C compiler (tests/capi/install checks that).
target_link_libraries(predikcs INTERFACE m)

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
