# SPDX-License-Identifier: MIT
# The KDL oracle: KDL + kdl_parser + urdfdom, for tests and benchmarks only (never linked into
# pks_core or pks_robots). Sets PKS_KDL_LIBRARIES and PKS_KDL_INCLUDE_DIRS in the caller's scope.
#
# kdl_parser's pkg-config file is broken on Debian and its CMake config drags in catkin, so it is
# found as a plain library; its header includes tinyxml2.h and tinyxml.h (libtinyxml2-dev, and
# libtinyxml-dev through liburdfdom-dev).
find_package(orocos_kdl REQUIRED)
find_library(PKS_KDL_PARSER_LIB kdl_parser)
find_library(PKS_URDFDOM_MODEL_LIB urdfdom_model)
find_library(PKS_TINYXML2_LIB tinyxml2)
find_path(PKS_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp)
foreach(_v PKS_KDL_PARSER_LIB PKS_URDFDOM_MODEL_LIB PKS_TINYXML2_LIB PKS_KDL_PARSER_INCLUDE_DIR)
  if(NOT ${_v})
    message(FATAL_ERROR "${_v} not found: install liborocos-kdl-dev libkdl-parser-dev liburdfdom-dev libtinyxml2-dev (tools/deps.sh build)")
  endif()
endforeach()
set(PKS_KDL_LIBRARIES ${PKS_KDL_PARSER_LIB} ${orocos_kdl_LIBRARIES} ${PKS_URDFDOM_MODEL_LIB} ${PKS_TINYXML2_LIB})
set(PKS_KDL_INCLUDE_DIRS ${orocos_kdl_INCLUDE_DIRS} ${PKS_KDL_PARSER_INCLUDE_DIR})
