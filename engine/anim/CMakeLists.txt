# strata_anim: mesh animations, deformation gradients, segmentation, skinning, fitting.
# CPU only (Eigen). Every .cpp of this folder belongs to the library.
file(GLOB STRATA_ANIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(strata_anim STATIC ${STRATA_ANIM_SOURCES})
add_library(strata::anim ALIAS strata_anim)
target_link_libraries(strata_anim PUBLIC strata_core Eigen3::Eigen)
target_include_directories(strata_anim SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIR})
target_compile_options(strata_anim PRIVATE ${STRATA_WARNINGS})
set_target_properties(strata_anim PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME anim)
strata_library(strata_anim)
