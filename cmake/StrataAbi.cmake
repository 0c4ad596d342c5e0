# The storage ABI (shaders/abi/storage_abi.json) -> abi/storage_abi.h (C++) and
# strata_abi.glsl (GLSL), generated at build time by cmake/gen_abi.cmake into
# ${STRATA_GENERATED_DIR}. The target strata_abi makes them; strata_core carries the include
# directory, the shaders add it to their include path and depend on the GLSL header.
set(STRATA_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
set(STRATA_ABI_JSON ${CMAKE_SOURCE_DIR}/shaders/abi/storage_abi.json)
set(STRATA_ABI_H ${STRATA_GENERATED_DIR}/abi/storage_abi.h)
set(STRATA_ABI_GLSL ${STRATA_GENERATED_DIR}/strata_abi.glsl)
file(MAKE_DIRECTORY ${STRATA_GENERATED_DIR}/abi)
add_custom_command(OUTPUT ${STRATA_ABI_H} ${STRATA_ABI_GLSL}
  COMMAND ${CMAKE_COMMAND} -DABI_JSON=${STRATA_ABI_JSON} -DOUT_H=${STRATA_ABI_H} -DOUT_GLSL=${STRATA_ABI_GLSL}
          -P ${CMAKE_SOURCE_DIR}/cmake/gen_abi.cmake
  DEPENDS ${STRATA_ABI_JSON} ${CMAKE_SOURCE_DIR}/cmake/gen_abi.cmake
  COMMENT "storage ABI -> abi/storage_abi.h, strata_abi.glsl"
  VERBATIM)
add_custom_target(strata_abi DEPENDS ${STRATA_ABI_H} ${STRATA_ABI_GLSL})
install(FILES ${STRATA_ABI_H} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/strata/abi COMPONENT strata_devel)
