# strata-view: the GLFW viewer (STRATA_BUILD_VIEWER, on when GLFW 3.3 is found). It shares the
# fit options of strata-anim (tools/anim/fit_setup.cpp) to play a fitted animation.
add_library(strata_view_core STATIC orbit.cpp script.cpp)
target_link_libraries(strata_view_core PUBLIC strata_core)
target_include_directories(strata_view_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(strata_view_core PRIVATE ${STRATA_WARNINGS})

add_executable(strata-view main.cpp swapchain.cpp ${PROJECT_SOURCE_DIR}/tools/anim/fit_setup.cpp
  ${PROJECT_SOURCE_DIR}/tools/anim/command.cpp)
target_link_libraries(strata-view PRIVATE strata_view_core strata_passes strata_anim strata_cli glfw)
target_compile_options(strata-view PRIVATE ${STRATA_WARNINGS})
strata_split_debug(strata-view)  # cmake/StrataLibrary.cmake
install(TARGETS strata-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The Dear ImGui panel, when Debian's libimgui-dev is there (headers and libimgui.a with the
# GLFW and Vulkan backends; its fonts need libstb). Without it the window title is the overlay.
find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui)
find_library(IMGUI_LIBRARY imgui)
find_library(STB_LIBRARY stb)
if(IMGUI_INCLUDE_DIR AND IMGUI_LIBRARY AND STB_LIBRARY AND EXISTS ${IMGUI_INCLUDE_DIR}/backends/imgui_impl_vulkan.h)
  option(STRATA_VIEWER_IMGUI "strata-view: the Dear ImGui panel (libimgui-dev)" ON)
else()
  set(STRATA_VIEWER_IMGUI OFF)
endif()
if(STRATA_VIEWER_IMGUI)
  message(STATUS "strata-view: Dear ImGui panel (${IMGUI_LIBRARY})")
  target_sources(strata-view PRIVATE ui.cpp)
  target_compile_definitions(strata-view PRIVATE STRATA_VIEW_IMGUI=1)
  target_include_directories(strata-view SYSTEM PRIVATE ${IMGUI_INCLUDE_DIR})
  target_link_libraries(strata-view PRIVATE ${IMGUI_LIBRARY} ${STB_LIBRARY})
else()
  message(STATUS "strata-view: no Dear ImGui (libimgui-dev); keys and the window-title overlay only")
endif()
