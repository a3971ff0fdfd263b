# One folder per stage's system(s), each a target xf::system_<folder>.
foreach(system expression fluid blush eyes render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${system}/CMakeLists.txt)
    add_subdirectory(${system})
  endif()
endforeach()
