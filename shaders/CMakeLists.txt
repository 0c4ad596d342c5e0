# Every .vert/.frag/.comp/.geom here is compiled to SPIR-V at build time (glslangValidator,
# Vulkan 1.3) and embedded in the strata_shaders library, so the engine finds its shaders
# wherever it is installed. gpu::shaderCode("zbuffer.frag") returns the words.
file(GLOB STRATA_SHADER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.vert ${CMAKE_CURRENT_SOURCE_DIR}/*.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/*.comp ${CMAKE_CURRENT_SOURCE_DIR}/*.geom)
set(SPV_DIR ${CMAKE_CURRENT_BINARY_DIR}/spv)
file(MAKE_DIRECTORY ${SPV_DIR})
set(headers)
set(entries)
set(includes)
foreach(src ${STRATA_SHADER_SOURCES})
  get_filename_component(name ${src} NAME)
  string(MAKE_C_IDENTIFIER "spv_${name}" var)
  set(out ${SPV_DIR}/${name}.h)
  add_custom_command(OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.3 -I${CMAKE_CURRENT_SOURCE_DIR}/include
            --vn ${var} --depfile ${out}.d -o ${out} ${src}
    DEPENDS ${src}
    DEPFILE ${out}.d
    COMMENT "GLSL -> SPIR-V ${name}"
    VERBATIM)
  list(APPEND headers ${out})
  string(APPEND includes "#include \"${name}.h\"\n")
  string(APPEND entries "    {\"${name}\", ${var}, sizeof(${var}) / sizeof(uint32_t)},\n")
endforeach()
configure_file(shader_registry.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/shader_registry.cpp @ONLY)
add_library(strata_shaders STATIC ${CMAKE_CURRENT_BINARY_DIR}/shader_registry.cpp ${headers})
target_include_directories(strata_shaders PRIVATE ${SPV_DIR} ${CMAKE_SOURCE_DIR}/engine)
set_target_properties(strata_shaders PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME shaders)
install(TARGETS strata_shaders EXPORT strataTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
