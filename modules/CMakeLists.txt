# Libraries, in dependency order. Each folder is one CMake target, xf::<folder>.
foreach(module math jobs ecs assets facs beads fluid surface emission skin blush eyes render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
