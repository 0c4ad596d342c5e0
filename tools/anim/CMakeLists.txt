# strata-anim: one executable, one subcommand per *_cmd.cpp file (each registers itself).
file(GLOB STRATA_ANIM_CMDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cmd.cpp)
add_executable(strata-anim main.cpp command.cpp ${STRATA_ANIM_CMDS})
target_link_libraries(strata-anim PRIVATE strata_anim)
target_compile_options(strata-anim PRIVATE ${STRATA_WARNINGS})
install(TARGETS strata-anim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
