# libFuzzer harnesses, one subfolder each (built only when PKS_FUZZ=ON with clang).
include(${CMAKE_SOURCE_DIR}/cmake/PksFuzz.cmake)
file(GLOB _pks_fuzz_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_d IN LISTS _pks_fuzz_dirs)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_d} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_d}/CMakeLists.txt)
    add_subdirectory(${_d})
  endif()
endforeach()
