# strata_core: CPU-only parts (errors, scene and mesh loading, images, the backend-free
# render-graph core). strata_anim: mesh animations, segmentation, skinning (Eigen).
# strata_gpu: the Vulkan layer and the graph's Vulkan executor.

add_library(strata_core STATIC
  scene/mesh.cpp
  scene/obj.cpp
  scene/ply.cpp
  scene/gltf.cpp
  scene/js_mesh.cpp
  scene/generators.cpp
  scene/scene.cpp
  scene/camera_spec.cpp
  scene/trim.cpp
  image/image.cpp
  graph/access.cpp
  graph/graph.cpp
  graph/pass_context.cpp
)
add_library(strata::core ALIAS strata_core)
target_include_directories(strata_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/strata>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(strata_core SYSTEM PUBLIC
  $<BUILD_INTERFACE:${GLM_INCLUDE_DIR}>)
target_include_directories(strata_core SYSTEM PRIVATE ${STB_INCLUDE_DIR} ${TINYGLTF_INCLUDE_DIR})
target_link_libraries(strata_core PUBLIC nlohmann_json::nlohmann_json Vulkan::Headers)
target_compile_options(strata_core PRIVATE ${STRATA_WARNINGS})
if(STRATA_GRAPH_CHECKS)
  set_source_files_properties(graph/pass_context.cpp PROPERTIES COMPILE_DEFINITIONS STRATA_GRAPH_CHECKS)
endif()
set_target_properties(strata_core PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME core)
# A sanitizer build's libraries need the sanitizer runtimes at link time: export the flags
# so that find_package(strata) users (tests/embed) link them too.
if(STRATA_SANITIZE_FLAGS)
  target_link_options(strata_core INTERFACE ${STRATA_SANITIZE_FLAGS})
endif()

add_subdirectory(anim)

strata_library(strata_core)  # cmake/StrataLibrary.cmake: install, objects of libstrata.so
install(DIRECTORY core scene image graph gpu anim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/strata
  COMPONENT strata_devel FILES_MATCHING PATTERN "*.h")

if(STRATA_BUILD_GPU)
  add_library(strata_gpu STATIC
    gpu/context.cpp
    gpu/resources.cpp
    gpu/pipeline.cpp
    gpu/queries.cpp
    gpu/graph_executor.cpp
  )
  add_library(strata::gpu ALIAS strata_gpu)
  target_link_libraries(strata_gpu PUBLIC strata_core Vulkan::Vulkan PRIVATE strata_shaders)
  # The generated headers: abi/storage_abi.h (cmake/StrataAbi.cmake), gpu/shader_names.h (shaders/).
  target_include_directories(strata_gpu PUBLIC $<BUILD_INTERFACE:${STRATA_GENERATED_DIR}>)
  add_dependencies(strata_gpu strata_abi strata_shaders)
  target_compile_options(strata_gpu PRIVATE ${STRATA_WARNINGS})
  set_target_properties(strata_gpu PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME gpu)
  if(STRATA_SANITIZE)
    target_compile_definitions(strata_gpu PRIVATE STRATA_KEEP_VULKAN_DRIVERS)  # gpu/context.cpp
    target_link_libraries(strata_gpu PRIVATE ${CMAKE_DL_LIBS})
  endif()
  strata_library(strata_gpu)
endif()
