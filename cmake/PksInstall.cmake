# SPDX-License-Identifier: MIT
# `make install` (cmake --install): the C ABI as a user gets it.
#   include/predikcs.h
#   lib/libpredikcs.a                         (the core and the robots merged in)
#   lib/cmake/predikcs/predikcsConfig.cmake   find_package(predikcs) -> predikcs::predikcs
#   lib/pkgconfig/predikcs.pc                 pkg-config --cflags --libs predikcs
# Both package files are relocatable: the prefix given at install time is the one they report.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS predikcs EXPORT predikcsTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_SOURCE_DIR}/capi/include/predikcs.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT predikcsTargets NAMESPACE predikcs::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/predikcs)

set(_pks_cfg_dir ${CMAKE_BINARY_DIR}/pks-package)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/predikcsConfig.cmake.in
                              ${_pks_cfg_dir}/predikcsConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/predikcs)
# Before 1.0 a minor release may change the contract (predikcs.h, "Version").
write_basic_package_version_file(${_pks_cfg_dir}/predikcsConfigVersion.cmake
                                 VERSION ${PKS_CAPI_VERSION} COMPATIBILITY SameMinorVersion)
configure_file(${CMAKE_SOURCE_DIR}/cmake/predikcs.pc.in ${_pks_cfg_dir}/predikcs.pc @ONLY)
install(FILES ${_pks_cfg_dir}/predikcsConfig.cmake ${_pks_cfg_dir}/predikcsConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/predikcs)
install(FILES ${_pks_cfg_dir}/predikcs.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
# The licence and the third-party notice (the generated robots' data licences) go with the
# library: a user who ships it ships them.
install(FILES ${CMAKE_SOURCE_DIR}/LICENSE ${CMAKE_SOURCE_DIR}/NOTICE
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
