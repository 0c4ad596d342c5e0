# strata_core: CPU-only parts (errors, scene and mesh loading, images, the backend-free
# render-graph core). strata_anim: mesh animations, segmentation, skinning (Eigen).
# strata_gpu: the Vulkan layer and the graph's Vulkan executor.

add_library(strata_core STATIC
  scene/mesh.cpp
  scene/obj.cpp
  graph/access.cpp
  graph/graph.cpp
)
add_library(strata::core ALIAS strata_core)
target_include_directories(strata_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/strata>)
target_include_directories(strata_core SYSTEM PUBLIC
  $<BUILD_INTERFACE:${GLM_INCLUDE_DIR}>)
target_include_directories(strata_core SYSTEM PRIVATE ${STB_INCLUDE_DIR} ${TINYGLTF_INCLUDE_DIR})
target_link_libraries(strata_core PUBLIC nlohmann_json::nlohmann_json Vulkan::Headers)
target_compile_options(strata_core PRIVATE ${STRATA_WARNINGS})
set_target_properties(strata_core PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME core)

add_subdirectory(anim)

install(TARGETS strata_core EXPORT strataTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY core scene image graph gpu anim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/strata
  FILES_MATCHING PATTERN "*.h")
