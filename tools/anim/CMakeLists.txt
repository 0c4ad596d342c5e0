# strata-anim: one executable, one subcommand per *_cmd.cpp file (each registers itself).
# play_cmd.cpp renders through the render graph (GPU skinning pass + zbuffer): it is built,
# and strata_passes linked, only with STRATA_BUILD_GPU.
file(GLOB STRATA_ANIM_CMDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cmd.cpp)
if(NOT STRATA_BUILD_GPU)
  list(REMOVE_ITEM STRATA_ANIM_CMDS ${CMAKE_CURRENT_SOURCE_DIR}/play_cmd.cpp ${CMAKE_CURRENT_SOURCE_DIR}/render_cmd.cpp)
endif()
if(STRATA_BUILD_GPU)
  set(STRATA_SEGMENT_RENDER segment_render_gpu.cpp)
else()
  set(STRATA_SEGMENT_RENDER segment_render_none.cpp)
endif()
add_executable(strata-anim main.cpp command.cpp fit_setup.cpp ${STRATA_SEGMENT_RENDER} ${STRATA_ANIM_CMDS})
target_link_libraries(strata-anim PRIVATE strata_anim strata_cli)
if(STRATA_BUILD_GPU)
  target_link_libraries(strata-anim PRIVATE strata_passes)
endif()
target_compile_options(strata-anim PRIVATE ${STRATA_WARNINGS})
strata_split_debug(strata-anim)  # cmake/StrataLibrary.cmake
install(TARGETS strata-anim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
