# strata_passes: one folder per method or effect (pass nodes), plus common/ (scene upload,
# readback) and the method registry.
add_library(strata_passes STATIC
  method.cpp
  common/scene_gpu.cpp
  common/readback.cpp
  common/buffer_readback.cpp
  zbuffer/zbuffer_pass.cpp
  common/fragment_capture.cpp
  common/exact_sizing.cpp
  ab_fixed/ab_fixed.cpp
  ab_linked/ab_linked.cpp
  ab_prefix/ab_prefix.cpp
  sbuffer/sbuffer.cpp
  kbuffer/kplus.cpp
  peel/peel.cpp
  peel/peel_loop.cpp
  peel/peel_cull.cpp
  peel/peel_table.cpp
  peel/variants/bun.cpp
  peel/variants/bun_ll.cpp
  peel/variants/coplanar_arrays.cpp
  peel/variants/ll.cpp
  peel/variants/trim.cpp
  peel/variants/trimdyn.cpp
  peel/trim_peel.cpp
  reference/reference.cpp
  trim/trim_setup.cpp
  trim/trim_reference.cpp
  trim/dyn_trim.cpp
  trim/dyn_resolve.cpp
  trim/dyn_reference.cpp
  trim/dyn_run.cpp
  trim/dyn_render.cpp
  trim/dyn_table.cpp
  skinning/skinning_pass.cpp
  deform/deform_pass.cpp
  frame/auto_method.cpp
  frame/frame.cpp
)
add_library(strata::passes ALIAS strata_passes)
target_include_directories(strata_passes PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/strata/passes>)
target_link_libraries(strata_passes PUBLIC strata_gpu)
target_compile_options(strata_passes PRIVATE ${STRATA_WARNINGS})
set_target_properties(strata_passes PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME passes)
strata_library(strata_passes)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/strata/passes
  COMPONENT strata_devel FILES_MATCHING PATTERN "*.h")
