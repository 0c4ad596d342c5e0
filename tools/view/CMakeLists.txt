# strata-view: the GLFW viewer (STRATA_BUILD_VIEWER, on when GLFW 3.3 is found). It shares the
# fit options of strata-anim (tools/anim/fit_setup.cpp) to play a fitted animation.
add_library(strata_view_core STATIC orbit.cpp script.cpp)
target_link_libraries(strata_view_core PUBLIC strata_core)
target_include_directories(strata_view_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(strata_view_core PRIVATE ${STRATA_WARNINGS})

add_executable(strata-view main.cpp swapchain.cpp ${PROJECT_SOURCE_DIR}/tools/anim/fit_setup.cpp
  ${PROJECT_SOURCE_DIR}/tools/anim/command.cpp)
target_link_libraries(strata-view PRIVATE strata_view_core strata_passes strata_anim glfw)
target_compile_options(strata-view PRIVATE ${STRATA_WARNINGS})
install(TARGETS strata-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
