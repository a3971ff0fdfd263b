# Google Benchmark executables. Not part of ctest; see README.md here for figures and commands.
foreach(area ecs assets facs fluid skin render tick)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
