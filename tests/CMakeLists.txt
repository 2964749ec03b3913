# Tests (CMocka, run by CTest). Each subfolder owns its own CMakeLists.txt.
file(GLOB _pks_tool_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_d IN LISTS _pks_tool_dirs)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_d} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_d}/CMakeLists.txt)
    add_subdirectory(${_d})
  endif()
endforeach()
