# Every .vert/.frag/.comp/.geom here is compiled to SPIR-V at build time (glslangValidator,
# Vulkan 1.3) and embedded in the strata_shaders library, so the engine finds its shaders
# wherever it is installed. gpu::shaderCode("zbuffer.frag") returns the words.
file(GLOB_RECURSE STRATA_SHADER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.vert ${CMAKE_CURRENT_SOURCE_DIR}/*.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/*.comp ${CMAKE_CURRENT_SOURCE_DIR}/*.geom)
set(SPV_DIR ${CMAKE_CURRENT_BINARY_DIR}/spv)
file(MAKE_DIRECTORY ${SPV_DIR})
set(headers)
set(entries)
set(includes)
# strata_shader(NAME SOURCE [DEFINES...]): compiles SOURCE as the embedded shader NAME.
macro(strata_shader name src)
  string(MAKE_C_IDENTIFIER "spv_${name}" var)
  set(out ${SPV_DIR}/${name}.h)
  set(stage_args)
  if(NOT name MATCHES "\\.(vert|frag|comp|geom)$")
    message(FATAL_ERROR "shader name ${name} needs a stage suffix")
  endif()
  string(REGEX MATCH "[a-z]+$" stage ${name})
  set(defs)
  foreach(d ${ARGN})
    list(APPEND defs -D${d})
  endforeach()
  add_custom_command(OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.3 -S ${stage} -I${CMAKE_CURRENT_SOURCE_DIR}/include
            ${defs} --vn ${var} --depfile ${out}.d -o ${out} ${src}
    DEPENDS ${src}
    DEPFILE ${out}.d
    COMMENT "GLSL -> SPIR-V ${name}"
    VERBATIM)
  list(APPEND headers ${out})
  string(APPEND includes "#include \"${name}.h\"\n")
  string(APPEND entries "    {\"${name}\", ${var}, sizeof(${var}) / sizeof(uint32_t)},\n")
endmacro()
foreach(src ${STRATA_SHADER_SOURCES})
  get_filename_component(name ${src} NAME)
  strata_shader(${name} ${src})
endforeach()
# k-buffer store variants from one template: spin lock, pixel interlock, no lock.
strata_shader(kplus_store_lock.frag ${CMAKE_CURRENT_SOURCE_DIR}/kbuffer/kplus_store.glsl KPLUS)
strata_shader(kplus_store_interlock.frag ${CMAKE_CURRENT_SOURCE_DIR}/kbuffer/kplus_store.glsl INTERLOCK)
strata_shader(kbuffer_store.frag ${CMAKE_CURRENT_SOURCE_DIR}/kbuffer/kplus_store.glsl NOLOCK)
# Peeling passes (passes/peel) from two templates: geometry passes and per-pixel steps.
foreach(pass init_min init_minmax f2b depth equal_ll equal_fp equal_kb equal_count equal_extract count_2p extract_2p
        dual dual_ll dual_fp bun_keys bun_payload bun_ll)
  string(TOUPPER ${pass} P)
  strata_shader(peel_${pass}.frag ${CMAKE_CURRENT_SOURCE_DIR}/peel/peel_geometry.glsl PASS_${P})
endforeach()
strata_shader(peel_count_2p_dual.frag ${CMAKE_CURRENT_SOURCE_DIR}/peel/peel_geometry.glsl PASS_COUNT_2P DUAL)
strata_shader(peel_extract_2p_dual.frag ${CMAKE_CURRENT_SOURCE_DIR}/peel/peel_geometry.glsl PASS_EXTRACT_2P DUAL)
foreach(step reset init f2b ll fp kb 3p 2p dual dual_ll dual_fp dual_2p bun)
  string(TOUPPER ${step} S)
  strata_shader(peel_step_${step}.comp ${CMAKE_CURRENT_SOURCE_DIR}/peel/peel_step.glsl STEP_${S})
endforeach()
# Trim variants that are their own pass nodes (passes/peel: trim_f2b, trim_dual, trim_2pass).
foreach(pass trim_init trim_layer trim_index trim_closest trim_shade)
  string(TOUPPER ${pass} P)
  strata_shader(${pass}.frag ${CMAKE_CURRENT_SOURCE_DIR}/trim/trim_geometry.glsl PASS_${P})
endforeach()
strata_shader(trim_init_dual.frag ${CMAKE_CURRENT_SOURCE_DIR}/trim/trim_geometry.glsl PASS_TRIM_INIT DUAL)
strata_shader(trim_layer_dual.frag ${CMAKE_CURRENT_SOURCE_DIR}/trim/trim_geometry.glsl PASS_TRIM_LAYER DUAL)
foreach(step reset init walk classify closest)
  string(TOUPPER ${step} S)
  strata_shader(trim_step_${step}.comp ${CMAKE_CURRENT_SOURCE_DIR}/trim/trim_step.glsl STEP_TRIM_${S})
endforeach()
strata_shader(trim_step_init_dual.comp ${CMAKE_CURRENT_SOURCE_DIR}/trim/trim_step.glsl STEP_TRIM_INIT DUAL)
# Resolve variants: every capture x every effect from one template (resolve.glsl).
foreach(capture ab_fixed ab_linked ab_prefix sbuffer kbuffer kb_mdt kb_mdt64 kplus_sb bun bun_ll)
  string(TOUPPER ${capture} CAP)
  foreach(effect oit over layer heat coplanar digest trim csg collide)
    string(TOUPPER ${effect} EFF)
    strata_shader(resolve_${capture}_${effect}.comp ${CMAKE_CURRENT_SOURCE_DIR}/resolve.glsl CAPTURE_${CAP} EFFECT_${EFF})
  endforeach()
endforeach()
configure_file(shader_registry.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/shader_registry.cpp @ONLY)
add_library(strata_shaders STATIC ${CMAKE_CURRENT_BINARY_DIR}/shader_registry.cpp ${headers})
target_include_directories(strata_shaders PRIVATE ${SPV_DIR} ${CMAKE_SOURCE_DIR}/engine)
set_target_properties(strata_shaders PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME shaders)
install(TARGETS strata_shaders EXPORT strataTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
