# SPDX-License-Identifier: MIT
# pks_add_subdirectories(): adds every subfolder of the current source folder that has a
# CMakeLists.txt, in sorted order. tests/, tools/ and fuzz/ use it so that each piece of work
# owns its own subfolder and nobody edits a shared list.
function(pks_add_subdirectories)
  # CONFIGURE_DEPENDS: a subfolder added later (a pull, a new tool) reconfigures the build.
  file(GLOB _dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
       ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT _dirs)
  foreach(_d IN LISTS _dirs)
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_d} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_d}/CMakeLists.txt)
      add_subdirectory(${_d})
    endif()
  endforeach()
endfunction()
