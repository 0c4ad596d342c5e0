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
set(shader_names)
# Measurement builds only (docs/PERFORMANCE.md, tools/setup/bench_floors.sh): floor variants of
# the store and resolve shaders that do less than the method needs (their images are wrong).
set(STRATA_SHADER_FLOOR "" CACHE STRING "measurement only: STORE_ATOMIC;RESOLVE_READ;RESOLVE_COUNT;RESOLVE_KEYS;PEEL_TEST")
# Measurement builds only (docs/PERFORMANCE.md "Subgroup-cooperative resolve"): the resolves of
# the contiguous captures with oit / over / digest sort each list across the 8 lanes of a
# subgroup (shaders/include/resolve_subgroup.glsl) instead of one pixel per lane.
option(STRATA_RESOLVE_SUBGROUP "measurement only: subgroup-cooperative resolve" OFF)
set(STRATA_RESOLVE_SUBGROUP_PROBE "0" CACHE STRING "measurement only: cost probe of the subgroup resolve (resolve_subgroup.glsl SG_PROBE)")
set(resolve_defs)
if(STRATA_RESOLVE_SUBGROUP)
  set(resolve_defs STRATA_RESOLVE_SUBGROUP SG_PROBE=${STRATA_RESOLVE_SUBGROUP_PROBE})
endif()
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
  foreach(f ${STRATA_SHADER_FLOOR})
    list(APPEND defs -DSTRATA_FLOOR_${f})
  endforeach()
  add_custom_command(OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.3 -S ${stage} -I${CMAKE_CURRENT_SOURCE_DIR}/include
            -I${STRATA_GENERATED_DIR} ${defs} --vn ${var} --depfile ${out}.d -o ${out} ${src}
    DEPENDS ${src} ${STRATA_ABI_GLSL}
    DEPFILE ${out}.d
    COMMENT "GLSL -> SPIR-V ${name}"
    VERBATIM)
  list(APPEND headers ${out})
  string(APPEND includes "#include \"${name}.h\"\n")
  string(APPEND entries "    {\"${name}\", ${var}, sizeof(${var}) / sizeof(uint32_t)},\n")
  string(APPEND shader_names "    \"${name}\",\n")
endmacro()
foreach(src ${STRATA_SHADER_SOURCES})
  get_filename_component(name ${src} NAME)
  strata_shader(${name} ${src})
endforeach()
# k-buffer store variants from one template: spin lock, pixel interlock, no lock.
strata_shader(kplus_store_lock.frag ${CMAKE_CURRENT_SOURCE_DIR}/kbuffer/kplus_store.glsl KPLUS)
strata_shader(kplus_store_interlock.frag ${CMAKE_CURRENT_SOURCE_DIR}/kbuffer/kplus_store.glsl INTERLOCK)
strata_shader(kbuffer_store.frag ${CMAKE_CURRENT_SOURCE_DIR}/kbuffer/kplus_store.glsl NOLOCK)
# ab_prefix's scan with subgroup arithmetic (where the device has it in compute shaders).
strata_shader(prefix_sum_subgroup.comp ${CMAKE_CURRENT_SOURCE_DIR}/prefix_sum.comp SUBGROUP_SCAN)
# Peeling passes (passes/peel): one .frag per geometry pass and one .comp per step in
# shaders/peel/, compiled by the glob above (passes/peel/peel_table.cpp names them).
# F2B's first iteration: peel_f2b.frag without the test against the last layer (early-z).
strata_shader(peel_f2b_first.frag ${CMAKE_CURRENT_SOURCE_DIR}/peel/peel_f2b.frag PEEL_FIRST_LAYER)
# Trim variants that are their own pass nodes (passes/peel: trim_f2b, trim_dual, trim_2pass):
# one .frag per geometry pass and one .comp per step in shaders/trim/, compiled by the glob.
# Resolve variants: every capture x every effect from one template (resolve.glsl).
foreach(capture ab_fixed ab_linked ab_prefix sbuffer kbuffer kb_mdt kb_mdt64 kplus_sb bun bun_ll)
  string(TOUPPER ${capture} CAP)
  foreach(effect oit over layer heat coplanar digest trim csg collide trimdyn)
    string(TOUPPER ${effect} EFF)
    strata_shader(resolve_${capture}_${effect}.comp ${CMAKE_CURRENT_SOURCE_DIR}/resolve.glsl CAPTURE_${CAP} EFFECT_${EFF} ${resolve_defs})
  endforeach()
endforeach()
configure_file(shader_registry.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/shader_registry.cpp @ONLY)
# The names as a constexpr list for C++ (gpu::shader(): a name CMake does not compile fails the build).
configure_file(shader_names.h.in ${STRATA_GENERATED_DIR}/gpu/shader_names.h @ONLY)
add_library(strata_shaders STATIC ${CMAKE_CURRENT_BINARY_DIR}/shader_registry.cpp ${headers})
add_dependencies(strata_shaders strata_abi)
target_include_directories(strata_shaders PRIVATE ${SPV_DIR} ${CMAKE_SOURCE_DIR}/engine)
set_target_properties(strata_shaders PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME shaders)
strata_library(strata_shaders)
