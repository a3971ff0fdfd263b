# The `xf` command-line tool: one file per subcommand under commands/, each registering itself with
# XF_COMMAND (see command.hpp). The sources are compiled into the executable (not a library) so the
# registrations are never dropped by the linker.
file(GLOB XF_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(xf main.cpp command.cpp ${XF_CLI_COMMANDS})
target_include_directories(xf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(xf PRIVATE xf::ecs xf::components)
# Link whichever modules and systems this tree has (each subcommand uses some of them).
foreach(dep assets facs fluid skin render extreme_face system_expression system_fluid system_blush system_render)
  if(TARGET xf::${dep})
    target_link_libraries(xf PRIVATE xf::${dep})
  endif()
endforeach()
xf_configure_target(xf)
install(TARGETS xf RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
