find_package(GTest REQUIRED)
include(GoogleTest)

# Every test carries a label: unit (CPU, fast), gpu (lavapipe, validation on),
# image (golden image diffs), data (../shared/data, skipped when absent), embed.
set(STRATA_TEST_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Real data (shared/data)")

add_executable(strata_unit_tests
  unit/test_obj.cpp
  unit/test_graph.cpp
  graph/test_graph_predicate.cpp
  unit/test_scene.cpp
  unit/test_bad_input.cpp
  unit/test_scene_requests.cpp
)
target_link_libraries(strata_unit_tests PRIVATE strata_core GTest::gtest_main)
target_compile_definitions(strata_unit_tests PRIVATE
  STRATA_SOURCE_DIR="${CMAKE_SOURCE_DIR}" STRATA_TEST_DATA_DIR="${STRATA_TEST_DATA_DIR}")
gtest_discover_tests(strata_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/anim/CMakeLists.txt)
  add_subdirectory(anim)
endif()

# The fuzz targets' inputs replayed through the normal build (tests/fuzz/README.md): every
# finding tools/setup/fuzz.sh kept under fuzz/regressions/<target>/, and the seeds.
foreach(t obj ply gltf scene anim)
  add_executable(fuzz_replay_${t} fuzz/fuzz_${t}.cpp fuzz/replay_main.cpp)
  target_link_libraries(fuzz_replay_${t} PRIVATE $<IF:$<STREQUAL:${t},anim>,strata_anim,strata_core>)
  add_test(NAME fuzz_replay.${t} COMMAND fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/${t}
           ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/${t})
  # A timeout: a regression input that runs for minutes is a finding too (fuzz.sh: -timeout=10).
  set_tests_properties(fuzz_replay.${t} PROPERTIES LABELS unit TIMEOUT 120 ENVIRONMENT "STRATA_FUZZ_TMP=${CMAKE_BINARY_DIR}")
endforeach()

if(STRATA_BUILD_GPU AND NOT TARGET strata_bench)  # vkbench's library, which the GPU tests link
  add_subdirectory(${CMAKE_SOURCE_DIR}/tools/vkbench/lib ${CMAKE_BINARY_DIR}/tools/vkbench/lib)
endif()
if(STRATA_BUILD_GPU)
  # The CPU trim reference (links strata_passes, runs without a device).
  # vkbench's command line and plan (the library strata_bench, no device).
  add_executable(strata_bench_unit_tests unit/test_vkbench_options.cpp)
  target_link_libraries(strata_bench_unit_tests PRIVATE strata_bench GTest::gtest_main)
  gtest_discover_tests(strata_bench_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

  add_executable(strata_trim_unit_tests unit/test_trim_reference.cpp unit/test_peel_table.cpp)
  target_link_libraries(strata_trim_unit_tests PRIVATE strata_passes GTest::gtest_main)
  gtest_discover_tests(strata_trim_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
  # Dynamic trim rules and the deformation tool (issue 12): CPU only.
  add_executable(strata_dyntrim_unit_tests unit/test_dyn_rules.cpp unit/test_deform_tool.cpp)
  target_link_libraries(strata_dyntrim_unit_tests PRIVATE strata_passes strata_anim GTest::gtest_main)
  gtest_discover_tests(strata_dyntrim_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

  add_executable(strata_gpu_tests
    gpu/test_gpu_core.cpp
    gpu/test_zbuffer.cpp
    gpu/test_abuffer.cpp
    gpu/test_kbuffer.cpp
    gpu/test_skinning.cpp
    gpu/test_peeling.cpp
    gpu/test_trim_peel.cpp
    gpu/test_coplanarity.cpp
    gpu/test_frame_slots.cpp
    gpu/test_trim.cpp
    gpu/test_trim_dynamic.cpp
    gpu/test_loss.cpp
    gpu/test_frame.cpp
    gpu/test_env.cpp
  )
  target_include_directories(strata_gpu_tests PRIVATE gpu)
  target_link_libraries(strata_gpu_tests PRIVATE strata_bench strata_anim GTest::gtest_main)
  target_compile_definitions(strata_gpu_tests PRIVATE
    STRATA_SOURCE_DIR="${CMAKE_SOURCE_DIR}" STRATA_TEST_DATA_DIR="${STRATA_TEST_DATA_DIR}"
    STRATA_TEST_COST_MODEL="${CMAKE_BINARY_DIR}/cost_model.json")
  # The cost model's file is set by gpu/test_env.cpp: ENVIRONMENT here carries one variable.
  gtest_discover_tests(strata_gpu_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gpu
    ENVIRONMENT "XDG_RUNTIME_DIR=${CMAKE_BINARY_DIR}/xdg")
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/xdg)

  # Shader names are checked at build time: gpu::shader() with a name shaders/CMakeLists.txt
  # does not compile must not compile (the same file with a compiled name must).
  foreach(check good bad)
    set(def)
    if(check STREQUAL "bad")
      set(def -DSTRATA_BAD_NAME)
    endif()
    add_test(NAME build.shader_name_${check}
      COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only ${def} -I${STRATA_GENERATED_DIR}
              ${CMAKE_CURRENT_SOURCE_DIR}/build_checks/shader_name.cpp)
    set_tests_properties(build.shader_name_${check} PROPERTIES LABELS unit)
  endforeach()
  # Passes only on the consteval refusal of that name (not on any other compile error).
  set_tests_properties(build.shader_name_bad PROPERTIES PASS_REGULAR_EXPRESSION "shader\\(.*zbuffer_typo\\.frag")
endif()

if(STRATA_BUILD_GPU AND STRATA_BUILD_TOOLS)
  add_executable(strata_image_tests image/test_golden.cpp)
  target_include_directories(strata_image_tests PRIVATE gpu)
  target_link_libraries(strata_image_tests PRIVATE strata_bench GTest::gtest_main)
  target_compile_definitions(strata_image_tests PRIVATE STRATA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(strata_image_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS image
    ENVIRONMENT "XDG_RUNTIME_DIR=${CMAKE_BINARY_DIR}/xdg")
endif()

if(STRATA_BUILD_GPU)
  # The examples built against a static install (the archives) and, with STRATA_SHARED, a
  # shared one (libstrata.so, which the programs must need), each through a plain find_package.
  set(_flavours static)
  if(STRATA_SHARED)
    list(APPEND _flavours shared)
  endif()
  foreach(flavour ${_flavours})
    if(flavour STREQUAL "static")
      set(name embed.find_package)
    else()
      set(name embed.find_package_shared)
    endif()
    add_test(NAME ${name}
      COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
              -DWORK_DIR=${CMAKE_BINARY_DIR}/embed_test_${flavour} -DFLAVOUR=${flavour} -DREADELF=${CMAKE_READELF}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/embed/run_embed_test.cmake)
    # The two install into separate prefixes but share the cost-model cache: one at a time.
    set_tests_properties(${name} PROPERTIES LABELS embed TIMEOUT 900 RESOURCE_LOCK strata_embed
      ENVIRONMENT "XDG_RUNTIME_DIR=${CMAKE_BINARY_DIR}/xdg;STRATA_COST_MODEL=${CMAKE_BINARY_DIR}/cost_model.json")
  endforeach()
  if(STRATA_SHARED)
    set_tests_properties(embed.find_package_shared PROPERTIES FIXTURES_SETUP strata_shared_prefix)
    # Asking a shared-only install for the static libraries is refused with the reason.
    add_test(NAME embed.find_package_missing_flavour
      COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/embed -B ${CMAKE_BINARY_DIR}/embed_test_missing
              -DCMAKE_PREFIX_PATH=${CMAKE_BINARY_DIR}/embed_test_shared/prefix -Dstrata_SHARED_LIBS=OFF)
    set_tests_properties(embed.find_package_missing_flavour PROPERTIES LABELS embed
      FIXTURES_REQUIRED strata_shared_prefix
      PASS_REGULAR_EXPRESSION "strata: the static libraries are not installed in")
  endif()
endif()
if(STRATA_SHARED)
  # libstrata.so exports the namespace strata and nothing else (cmake/strata.map).
  add_test(NAME embed.shared_symbols
    COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:strata_shared> -DNM=${CMAKE_NM} -DREADELF=${CMAKE_READELF}
            -DSOVERSION=${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
            "-DHEADER_DIRS=${CMAKE_SOURCE_DIR}/engine;${CMAKE_SOURCE_DIR}/passes;${CMAKE_SOURCE_DIR}/include"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/embed/check_symbols.cmake)
  set_tests_properties(embed.shared_symbols PROPERTIES LABELS "embed;unit")
endif()

# Command-line behaviour of the tools: the main job works, bad input gets one message
# naming the file and the problem, and a non-zero exit.
function(strata_cli_test name rc regex)
  add_test(NAME cli.${name}
    COMMAND ${CMAKE_COMMAND} "-DCMD=${ARGN}" -DEXPECT_RC=${rc} "-DEXPECT_OUTPUT=${regex}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_cli.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS cli ENVIRONMENT "XDG_RUNTIME_DIR=${CMAKE_BINARY_DIR}/xdg")
endfunction()
# As strata_cli_test, and the output must NOT match `reject` (e.g. no method ran); progress
# lines on stderr are allowed.
function(strata_cli_test_reject name rc regex reject)
  add_test(NAME cli.${name}
    COMMAND ${CMAKE_COMMAND} "-DCMD=${ARGN}" -DEXPECT_RC=${rc} "-DEXPECT_OUTPUT=${regex}" "-DREJECT_OUTPUT=${reject}"
            -DMULTILINE_OK=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_cli.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS cli ENVIRONMENT "XDG_RUNTIME_DIR=${CMAKE_BINARY_DIR}/xdg")
endfunction()
if(STRATA_BUILD_GPU AND STRATA_BUILD_TOOLS)
  set(VKB $<TARGET_FILE:vkbench>)
  set(BAD ${CMAKE_CURRENT_SOURCE_DIR}/tools/bad)
  strata_cli_test(vkbench_default 0 "zbuffer +total.*validation: 0 warnings/errors.*results ->"
    ${VKB} --validation --size 320x240 --frames 2 --json ${CMAKE_BINARY_DIR}/cli/default.json --png ${CMAKE_BINARY_DIR}/cli)
  # Issue 17: a method's storage against its exact need, without the frame's output image
  # (every method makes one): the exactly sized captures hold exactly what they need.
  strata_cli_test(vkbench_storage_exact 0
    "storage +needed +x need\nzbuffer [^\n]* 1\\.000\nab_prefix [^\n]* 1\\.000\nsbuffer [^\n]* 1\\.000\nsbuffer_eq51 [^\n]* 1\\.000\n"
    ${VKB} --methods zbuffer,ab_prefix,sbuffer,sbuffer_eq51 --size 320x240 --frames 1 --warmup 0)
  strata_cli_test(vkbench_list 0 "zbuffer +z-buffer.*supported.*shaderBufferInt64Atomics" ${VKB} --list)
  # Issue 12: the static-vs-dynamic trim table (passes/trim/dyn_table.h), every variant checked
  # against the CPU references; a malformed spec is a usage error.
  strata_cli_test(vkbench_trim_dynamic 0
    "ab_linked +528 +[0-9]+ +[0-9]+ +[0-9]+ +[0-9]+ .*static 0 wrong 0 flagged; dynamic 0 wrong 0 flagged.*trim_dual.*validation: 0 warnings/errors"
    ${VKB} --trim-dynamic "builtin:sphere?segments=24@${CMAKE_SOURCE_DIR}/assets/strokes/sphere_push.json" --size 96x72
    --frames 1 --pool 24 --slots 24 --validation --csv ${CMAKE_BINARY_DIR}/cli/trim_dynamic.csv)
  strata_cli_test(vkbench_trim_dynamic_bad_spec 2 "error: --trim-dynamic: expected table or MESH@STROKES"
    ${VKB} --trim-dynamic builtin:sphere --size 32x24)
  # Peeling: the passes each ran, the bound, culling refused by name where it cannot apply.
  strata_cli_test(vkbench_peeling 0 "f2b +geometry passes run: [0-9]+ \\([0-9]+ iterations peeled\\).*dual_2p +geometry passes run.*validation: 0 warnings/errors"
    ${VKB} --validation --scene builtin:threecubes --size 160x120 --frames 1 --warmup 0 --methods f2b,dual_2p,bun_ll)
  strata_cli_test(vkbench_peeling_bound 0 "reached --max-passes 3: [0-9]+ pixels were still peeling"
    ${VKB} --scene builtin:quads --size 160x120 --frames 1 --warmup 0 --methods f2b_2p --max-passes 3 --no-accuracy)
  strata_cli_test(vkbench_peeling_too_few_passes 1 "error: --max-passes: f2b_3p needs at least 3 geometry passes \\(got 2\\)"
    ${VKB} --size 160x120 --frames 1 --methods f2b_3p --max-passes 2 --no-accuracy)
  strata_cli_test(vkbench_culling_refused 0 "dual +skipped: no geometry culling.*f2b +geometry passes run: [0-9]+ \\([0-9]+ iterations peeled\\), culling skipped [0-9]+ object draws"
    ${VKB} --scene "builtin:peelstack?slices=24&layers=4" --size 160x120 --frames 1 --warmup 0 --methods dual,f2b --culling --pool 16 --no-accuracy)
  strata_cli_test(vkbench_composite_effect 1 "error: --peel-composite: composites transparency only"
    ${VKB} --size 160x120 --frames 1 --methods f2b --peel-composite --effect heat:4 --no-accuracy)
  strata_cli_test(vkbench_missing_scene 1 "error: /nonexistent/scene.json: cannot open scene file"
    ${VKB} --scene /nonexistent/scene.json)
  strata_cli_test(vkbench_bad_json 1 "error: ${BAD}/truncated.json: malformed JSON" ${VKB} --scene ${BAD}/truncated.json)
  strata_cli_test(vkbench_wrong_type 1 "error: ${BAD}/wrong_type.json: objects\\[0\\].color\\[1\\]: expected a number"
    ${VKB} --scene ${BAD}/wrong_type.json)
  # Trim, CSG, clipping (thesis ch. 8): one run with the exact rows, and bad input by name.
  strata_cli_test(vkbench_trim_csg 0 "ab_linked +[0-9.]+ +\\([0-9.]+\\.\\.[0-9.]+\\) +[0-9.]+ [KM]iB +- +100\\.00% +0 +0 .*time ratios to ab_fixed.*validation: 0 warnings/errors"
    ${VKB} --validation --scene builtin:cubeminus --size 160x120 --frames 1 --warmup 0 --effect csg
    --methods ab_fixed,ab_linked,kplus_array,zbuffer)
  strata_cli_test(vkbench_trim_peel 0 "trim_f2b +[0-9.]+ .* +[0-9]+ +100\\.00% +0 +0 .*trim_dual +[0-9.]+ .* +[0-9]+ +100\\.00% +0 +0 .*trim_2pass +[0-9.]+ .* +3 +100\\.00% +0 +0 .*validation: 0 warnings/errors"
    ${VKB} --validation --scene builtin:selfcross --size 160x120 --frames 1 --warmup 0 --effect trim:border
    --clip 0,-0.35,0,0.37,-0.58,0.73 --cap --methods trim_f2b,trim_dual,trim_2pass)
  strata_cli_test(vkbench_trim_peel_bound 0 "trim_f2b +[0-9.]+ .* +3 +[0-9.]+% +[1-9][0-9]* +0 "
    ${VKB} --scene builtin:selfcross --size 160x120 --frames 1 --warmup 0 --effect trim:border
    --clip 0,-0.35,0,0.37,-0.58,0.73 --max-passes 3 --methods trim_f2b)
  strata_cli_test(vkbench_trim_collide 0 "colliding; pairs: a-b.*kplus_sb +.*100\\.00%"
    ${VKB} --scene builtin:csgpair --size 160x120 --frames 1 --warmup 0 --effect collide --methods ab_prefix,kplus_sb --k 16)
  strata_cli_test(vkbench_trim_small_k_flagged 0 "kplus_array +[0-9.]+ .* +[0-9.]+% +[1-9][0-9]* +0 "
    ${VKB} --scene builtin:selfcross --size 160x120 --frames 1 --warmup 0 --effect trim:border
    --clip 0,-0.3,0,0.2,0.3,1 --methods kplus_array --k 2)
  strata_cli_test(vkbench_csg_unknown_object 1 "error: ${BAD}/csg_unknown.json: csg\\[2\\]: unknown object 'ghost'"
    ${VKB} --scene ${BAD}/csg_unknown.json --effect csg)
  strata_cli_test(vkbench_csg_cycle 1 "error: ${BAD}/csg_cycle.json: csg_define.y\\[2\\]: cycle in csg_define: x -> y -> x"
    ${VKB} --scene ${BAD}/csg_cycle.json --effect csg)
  strata_cli_test(vkbench_clip_zero_normal 1 "error: ${BAD}/clip_zero.json: clip.normal: the clip plane's normal is zero"
    ${VKB} --scene ${BAD}/clip_zero.json --effect trim)
  strata_cli_test(vkbench_trim_rule_unknown 1 "error: ${BAD}/rule_unknown.json: rule: unknown trim rule 'nonzero'"
    ${VKB} --scene ${BAD}/rule_unknown.json --effect trim)
  strata_cli_test(vkbench_trim_effect_rule_unknown 2 "error: --effect: unknown trim rule 'even'"
    ${VKB} --effect trim:even)
  strata_cli_test(vkbench_csg_without_expression 1 "error: <built-in:default>: csg: the scene has no 'csg' expression"
    ${VKB} --effect csg --size 64x48)
  strata_cli_test(vkbench_clip_option_zero 2 "error: --clip: the clip plane's normal is zero"
    ${VKB} --effect trim --clip 0,0,0,0,0,0)
  strata_cli_test(vkbench_nan_obj 1 "error: ${BAD}/nan.obj:2: non-finite coordinate" ${VKB} --scene ${BAD}/nan_scene.json)
  strata_cli_test(vkbench_truncated_obj 1 "error: ${BAD}/truncated.obj:3: vertex record with fewer than 3" ${VKB} --scene ${BAD}/truncated_scene.json)
  strata_cli_test(vkbench_unknown_method 2 "error: --methods: unknown method 'abuffer' \\(known: zbuffer" ${VKB} --methods abuffer)
  strata_cli_test(vkbench_bad_size 2 "error: --size: expected an integer in 1..65536" ${VKB} --size 0x10)
  strata_cli_test(vkbench_size_over_limit 1 "error: viewport 20000x100 is outside 1..[0-9]+ x 1..[0-9]+ \\(maxFramebufferWidth" ${VKB} --size 20000x100 --frames 1)
  strata_cli_test(vkbench_pool_over_limit 1 "error: ab_fixed does not fit: node pool 'ab_fixed.slots' needs [0-9]+ MiB, more than 4 storage bindings"
    ${VKB} --methods ab_fixed,zbuffer --slots 1024 --size 1024x768 --frames 1 --no-accuracy)
  strata_cli_test(vkbench_unknown_option 2 "error: --frame: unknown option" ${VKB} --frame 3)
  # Issue 18, defect 4: outputs are checked before any work (a path under a regular file
  # can be created by nobody, root included), exit 1, one message naming the path.
  foreach(opt json csv)
    strata_cli_test_reject(vkbench_unwritable_${opt} 1 "error: /proc/version/out.${opt}: cannot create its folder"
      "zbuffer +total|accuracy against" ${VKB} --size 64x48 --frames 1 --${opt} /proc/version/out.${opt})
  endforeach()
  foreach(opt png dot charts)
    strata_cli_test_reject(vkbench_unwritable_${opt} 1 "error: /proc/version/${opt}: cannot create the"
      "zbuffer +total|accuracy against" ${VKB} --size 64x48 --frames 1 --${opt} /proc/version/${opt})
  endforeach()
  strata_cli_test(vkbench_creates_output_folders 0 "results ->" ${VKB} --size 32x24 --frames 1 --warmup 0
    --json ${CMAKE_BINARY_DIR}/cli/new/a/b.json --csv ${CMAKE_BINARY_DIR}/cli/new/c/d.csv --png ${CMAKE_BINARY_DIR}/cli/new/png)
  # Issue 15: --help, --version, --opt=value, usage errors exit 2 with one message.
  strata_cli_test(vkbench_help 0 "usage: vkbench \\[OPTIONS\\].*--sweep KIND.*--charts DIR.*Exit codes: 0 ok" ${VKB} --help)
  strata_cli_test(vkbench_version 0 "vkbench 0\\.[0-9]+\\.[0-9]+ \\(" ${VKB} --version)
  strata_cli_test(vkbench_opt_equals_value 0 "zbuffer +total" ${VKB} --size=32x24 --frames=1 --warmup=0 --no-accuracy)
  strata_cli_test(vkbench_last_value_wins 0 "64x48, 1 frames" ${VKB} --size 10x10 --size=64x48 --frames 1 --warmup 0 --no-accuracy)
  # Issue 13: auto's requirement and budget refused by name; the interleaved regret run (its
  # cost model the build tree's, as the GPU tests'); a budget only peeling fits picks peeling.
  strata_cli_test(vkbench_bad_accuracy 2 "error: --accuracy: requirement: 'k-nearest:0': K must be an integer in 1..1024"
    ${VKB} --methods auto --accuracy k-nearest:0 --size 32x24 --frames 1)
  strata_cli_test(vkbench_bad_accuracy_kind 2 "error: --accuracy: requirement: 'fast': unknown accuracy requirement"
    ${VKB} --methods auto --accuracy fast --size 32x24 --frames 1)
  strata_cli_test(vkbench_bad_budget 2 "error: --budget: expected MiB in \\(0, 1048576\\], got '0'"
    ${VKB} --methods auto --budget 0 --size 32x24 --frames 1)
  strata_cli_test(vkbench_regret_bad_rounds 2 "error: --regret: "
    ${VKB} --regret 1 --size 32x24)
  strata_cli_test(vkbench_regret 0 "regret: auto exact met; regret [0-9.]+ \\[95% [0-9.]+\\.\\.[0-9.]+\\] over 3 interleaved rounds"
    ${VKB} --validation --scene builtin:quads --size 64x48 --warmup 1 --regret 3)
  strata_cli_test(vkbench_regret_peeling_budget 0 "auto -> (f2b|dual): exact required"
    ${VKB} --scene "builtin:synthetic?n=24" --size 64x48 --warmup 1 --regret 3 --budget 0.5)
  strata_cli_test(vkbench_auto_budget_none_fits 1 "no method meets 'exact' within 0.1 MiB on this scene: ab_fixed: .* \\| f2b: loses coplanar fragments \\(Cp 0.500 > 0\\)"
    ${VKB} --scene "builtin:synthetic?n=24&cp=0.5" --size 64x48 --frames 1 --methods auto --budget 0.1)
  foreach(t vkbench_regret vkbench_regret_peeling_budget vkbench_auto_budget_none_fits)
    set_tests_properties(cli.${t} PROPERTIES
      ENVIRONMENT "XDG_RUNTIME_DIR=${CMAKE_BINARY_DIR}/xdg;STRATA_COST_MODEL=${CMAKE_BINARY_DIR}/cost_model.json")
  endforeach()
  strata_cli_test(vkbench_missing_value 2 "error: command line: --size: 1 required WxH missing" ${VKB} --size)
  strata_cli_test(vkbench_bad_sweep_value 2 "error: --sweep k: expected an integer in 1..1024, got 'x'" ${VKB} --sweep k:x)
  strata_cli_test(vkbench_unknown_sweep 2 "error: --sweep: unknown sweep 'colour'" ${VKB} --sweep colour)
  # Charts: CSV + matplotlib SVGs on a tiny budget sweep of a scene named 'R&D <test>' (valid
  # XML), --no-accuracy says what it leaves out, a Python without matplotlib is refused first.
  find_program(STRATA_TEST_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT STRATA_TEST_PYTHON3)
    find_program(STRATA_TEST_PYTHON3 NAMES python3)
  endif()
  if(STRATA_TEST_PYTHON3)
    add_test(NAME cli.vkbench_charts
      COMMAND ${STRATA_TEST_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_charts.py ${VKB} ${CMAKE_BINARY_DIR}/cli/charts_test)
    set_tests_properties(cli.vkbench_charts PROPERTIES LABELS cli TIMEOUT 300
      ENVIRONMENT "XDG_RUNTIME_DIR=${CMAKE_BINARY_DIR}/xdg")
  endif()
  # Issue 18, defect 8: a method that does not fit fails the run under --sweep too.
  strata_cli_test_reject(vkbench_sweep_unfit_exit 1 "ab_fixed skipped.*error: ab_fixed \\(sweep point 1024x768\\) does not fit"
    "NO-SUCH-TEXT" ${VKB} --methods ab_fixed --slots 1024 --frames 1 --warmup 0 --no-accuracy --sweep resolution:32x24,1024x768)
endif()
if(STRATA_BUILD_TOOLS)
  strata_cli_test(anim_missing_dir 1 "error: /nonexistent/seq: not a folder of OBJ frames"
    $<TARGET_FILE:strata-anim> info --anim /nonexistent/seq)
endif()
if(STRATA_BUILD_GPU AND STRATA_BUILD_TOOLS)
  strata_cli_test(vkbench_sweep_csv 0 "k=2 +kplus_array [0-9.]+ ms +kplus_heap.*rows ->"
    ${VKB} --scene "builtin:synthetic?n=8&pd=0.3" --methods kplus_array,kplus_heap --size 64x48 --frames 1 --sweep k:2,4
    --csv ${CMAKE_BINARY_DIR}/cli/k.csv)
  strata_cli_test(vkbench_coplanar_effect 0 "coplanarity: Cp = 1\\.0000 .*Rh of f2b = 0\\.3333.*results ->"
    ${VKB} --scene "builtin:coplanar?copies=3&mode=exact" --methods ab_prefix --effect coplanar --size 64x48 --frames 1
    --png ${CMAKE_BINARY_DIR}/cli/coplanar --json ${CMAKE_BINARY_DIR}/cli/coplanar.json)
  strata_cli_test(vkbench_sweep_coplanarity 0 "cp=0\\.5 +ab_prefix [0-9.]+ ms +\\(scene Cp 0\\.500, Rh of f2b 0\\.667\\).*rows ->"
    ${VKB} --scene "builtin:synthetic?n=4&pd=0.5" --methods ab_prefix --size 64x48 --frames 1 --sweep coplanarity:0,0.5
    --csv ${CMAKE_BINARY_DIR}/cli/cp.csv)
  strata_cli_test(vkbench_sweep_coplanarity_needs_synthetic 1 "error: --sweep coplanarity: needs --scene builtin:synthetic"
    ${VKB} --scene builtin:threecubes --sweep coplanarity)
  strata_cli_test(vkbench_bad_effect 2 "error: --effect: unknown effect 'glow'" ${VKB} --effect glow)
  strata_cli_test(vkbench_bad_builtin 1 "error: builtin:synthetic\\?n=0: n must be a number in" ${VKB} --scene "builtin:synthetic?n=0")
endif()
if(STRATA_BUILD_TOOLS AND STRATA_BUILD_GPU)
  strata_cli_test(anim_play_missing_dir 1 "error: /nonexistent/seq: not a folder of OBJ frames"
    $<TARGET_FILE:strata-anim> play --anim /nonexistent/seq --bones 4 --method rest --model lbs --out ${CMAKE_BINARY_DIR}/cli/play)
  strata_cli_test(anim_play_bad_frames 2 "error: strata-anim play: --frames A:B needs A < B, got '4:2'"
    $<TARGET_FILE:strata-anim> play --anim /nonexistent/seq --bones 4 --method rest --model lbs --frames 4:2 --out ${CMAKE_BINARY_DIR}/cli/play)
  strata_cli_test(anim_play_unwritable_out 1 "error: /proc/version/play: cannot create the output folder \\(--out\\)"
    $<TARGET_FILE:strata-anim> play --anim /nonexistent/seq --bones 4 --method rest --model lbs --out /proc/version/play)
  strata_cli_test(anim_segment_unwritable_png 1 "error: /proc/version/png: cannot create the PNG folder \\(--png\\)"
    $<TARGET_FILE:strata-anim> segment --anim /nonexistent/seq --png /proc/version/png)
  strata_cli_test(anim_play_no_out 2 "error: strata-anim play: --out DIR is required"
    $<TARGET_FILE:strata-anim> play --anim /nonexistent/seq --bones 4 --method rest --model lbs)
  # strata-anim render (issue 12): the dynamic trim of a deforming sphere, validation on; bad
  # strokes, rules and captures refused by name.
  set(STROKES ${CMAKE_SOURCE_DIR}/assets/strokes)
  strata_cli_test(anim_render_sphere 0 "frame +14 +reference .*coherence: .*validation: 0 warnings/errors"
    $<TARGET_FILE:strata-anim> render --mesh "builtin:sphere?segments=24" --strokes ${STROKES}/sphere_push.json
    --size 96x72 --coherence --validation --out ${CMAKE_BINARY_DIR}/cli/render_sphere)
  strata_cli_test(anim_render_csg 0 "frame +14 +reference .*flagged +0 .*validation: 0 warnings/errors"
    $<TARGET_FILE:strata-anim> render --mesh "builtin:sphere?segments=24" --strokes ${STROKES}/sphere_push.json
    --csg difference --strokes2 ${STROKES}/sphere_pull_left.json --size 96x72 --validation --out ${CMAKE_BINARY_DIR}/cli/render_csg)
  # The dynamic rules on multi-pass peeling (trimdyn_f2b), and its bound flagged (exit 1).
  strata_cli_test(anim_render_peel 0 "frame +14 +reference .*flagged +0 .*validation: 0 warnings/errors"
    $<TARGET_FILE:strata-anim> render --mesh "builtin:sphere?segments=24" --strokes ${STROKES}/sphere_push.json
    --capture trimdyn_f2b --rule homogeneous --clip 0,0,0.2,0.3,0.2,1 --cap --size 96x72 --validation
    --out ${CMAKE_BINARY_DIR}/cli/render_peel)
  strata_cli_test(anim_render_peel_dual 0 "frame +14 +follow .*flagged +0 .*validation: 0 warnings/errors"
    $<TARGET_FILE:strata-anim> render --mesh "builtin:sphere?segments=24" --strokes ${STROKES}/sphere_push.json
    --capture trimdyn_dual --reference strokes --clip 0,0,-0.1,0,0,-1 --cap --size 96x72 --validation
    --out ${CMAKE_BINARY_DIR}/cli/render_peel_dual)
  strata_cli_test(anim_render_peel_bound 1 "pixel-frames flagged .*--max-passes"
    $<TARGET_FILE:strata-anim> render --mesh "builtin:sphere?segments=24" --strokes ${STROKES}/sphere_push.json
    --capture trimdyn_f2b --max-passes 3 --size 96x72 --out ${CMAKE_BINARY_DIR}/cli/render_peel_bound)
  strata_cli_test(anim_render_bad_csg 2 "error: --csg: unknown CSG operation 'xor'"
    $<TARGET_FILE:strata-anim> render --mesh builtin:sphere --strokes ${STROKES}/sphere_push.json --csg xor --out ${CMAKE_BINARY_DIR}/cli/r)
  strata_cli_test(anim_render_bad_rule 2 "error: --rule: unknown dynamic trim rule 'sticky'"
    $<TARGET_FILE:strata-anim> render --mesh builtin:sphere --strokes ${STROKES}/sphere_push.json --rule sticky --out ${CMAKE_BINARY_DIR}/cli/r)
  strata_cli_test(anim_render_bad_vertex 1 "error: ${BAD}/strokes_vertex.json: strokes\\[0\\].vertex: 99999 is not a vertex of the mesh"
    $<TARGET_FILE:strata-anim> render --mesh builtin:sphere --strokes ${BAD}/strokes_vertex.json --out ${CMAKE_BINARY_DIR}/cli/r)
  strata_cli_test(anim_render_nan 1 "error: ${BAD}/strokes_nan.json: strokes\\[0\\].displacement: not a finite number"
    $<TARGET_FILE:strata-anim> render --mesh builtin:sphere --strokes ${BAD}/strokes_nan.json --out ${CMAKE_BINARY_DIR}/cli/r)
  strata_cli_test(anim_render_no_lists 1 "error: zbuffer: no dynamic trim variant"
    $<TARGET_FILE:strata-anim> render --mesh "builtin:sphere?segments=16" --strokes ${STROKES}/sphere_push.json --capture zbuffer
    --size 32x24 --out ${CMAKE_BINARY_DIR}/cli/r)
  # Temporal coherence (passes/README.md): the confluent rule flips no pixel away from moving
  # geometry on the crossing dents and on the clipped torus whose fingers cross the hole into
  # the opposite tube, where the static parity rule does flip (the measure is not trivially
  # 0); a rule that trims unmoved surfaces behind swept volumes (constructive-or) flips too.
  strata_cli_test(anim_render_coherence_dents 0 "coherence: pick flips away from moving geometry: dynamic 0 of [1-9][0-9]* "
    $<TARGET_FILE:strata-anim> render --mesh builtin:sphere --strokes ${STROKES}/sphere_dents_cross.json
    --size 128x96 --coherence --out ${CMAKE_BINARY_DIR}/cli/render_coh_dents)
  strata_cli_test(anim_render_coherence_torus 0
    "coherence: pick flips away from moving geometry: dynamic 0 of [1-9][0-9]* .*static rules: parity [1-9][0-9]* of"
    $<TARGET_FILE:strata-anim> render --mesh "builtin:torus?level=3" --strokes ${STROKES}/torus_fingers.json
    --clip 0,0,0,0,1,0 --cap --size 128x96 --coherence --validation
    --coherence-csv ${CMAKE_BINARY_DIR}/cli/render_coh_torus.csv --out ${CMAKE_BINARY_DIR}/cli/render_coh_torus)
  strata_cli_test(anim_render_coherence_constructive 0 "coherence: pick flips away from moving geometry: dynamic [1-9][0-9]* of"
    $<TARGET_FILE:strata-anim> render --mesh builtin:sphere --strokes ${STROKES}/sphere_push.json --rule constructive-or
    --size 128x96 --coherence --out ${CMAKE_BINARY_DIR}/cli/render_coh_constructive)
  strata_cli_test(anim_render_coherence_csv_alone 2 "error: strata-anim render: --coherence-csv needs --coherence"
    $<TARGET_FILE:strata-anim> render --mesh builtin:sphere --strokes ${STROKES}/sphere_push.json
    --coherence-csv ${CMAKE_BINARY_DIR}/cli/r.csv --out ${CMAKE_BINARY_DIR}/cli/r)
  if(EXISTS ${STRATA_TEST_DATA_DIR}/anim/horse-gallop)
    # A fitted, GPU-skinned real animation made self-crossing by the tool, trimmed frame by frame.
    strata_cli_test(anim_render_horse 0 "GPU skinning.*frame +3 +reference .*flagged +0 .*validation: 0 warnings/errors"
      $<TARGET_FILE:strata-anim> render --anim ${STRATA_TEST_DATA_DIR}/anim/horse-gallop --bones 8 --method rest --model lbs
      --frames 0:4 --strokes ${STROKES}/horse_push.json --size 160x120 --validation --out ${CMAKE_BINARY_DIR}/cli/render_horse)
    set_tests_properties(cli.anim_render_horse PROPERTIES LABELS "cli;data")
  endif()
endif()
if(STRATA_BUILD_TOOLS)
  # Issue 18, defects 4, 9, 11: one output rule and one input rule for every command.
  set(ANIM $<TARGET_FILE:strata-anim>)
  strata_cli_test(anim_skin_out_not_gltf 1 "error: ${CMAKE_BINARY_DIR}/cli/o.txt: the glTF output \\(--out\\) must end in .gltf or .glb"
    ${ANIM} skin --anim /nonexistent/seq --bones 4 --method rest --model lbs --out ${CMAKE_BINARY_DIR}/cli/o.txt)
  strata_cli_test(anim_skin_creates_out_folder 1 "error: /nonexistent/seq: not a folder of OBJ frames or a .gltf/.glb file"
    ${ANIM} skin --anim /nonexistent/seq --bones 4 --method rest --model lbs --out ${CMAKE_BINARY_DIR}/cli/skin_new/x/o.glb)
  strata_cli_test(anim_segment_unwritable_out 1 "error: /proc/version/seg.json: cannot create its folder"
    ${ANIM} segment --anim /nonexistent/seq --clusters 8 --out /proc/version/seg.json)
  strata_cli_test(anim_skin_unwritable_out 1 "error: /proc/version/o.glb: cannot create its folder"
    ${ANIM} skin --anim /nonexistent/seq --bones 4 --method rest --model lbs --out /proc/version/o.glb)
  if(EXISTS /usr/share/assimp/models/glTF2/simple_skin/simple_skin.gltf)
    strata_cli_test(anim_info_gltf 0 "simple_skin: [0-9]+ vertices, [0-9]+ faces, [0-9]+ poses"
      ${ANIM} info --anim /usr/share/assimp/models/glTF2/simple_skin/simple_skin.gltf)
  endif()
  strata_cli_test(anim_segment_missing_dir 1 "error: /nonexistent/seq: not a folder of OBJ frames"
    $<TARGET_FILE:strata-anim> segment --anim /nonexistent/seq --clusters 8 --out ${CMAKE_BINARY_DIR}/cli/seg.json)
  strata_cli_test(anim_skin_missing_dir 1 "error: /nonexistent/seq: not a folder of OBJ frames"
    $<TARGET_FILE:strata-anim> skin --anim /nonexistent/seq --bones 4 --method rest --model lbs --out ${CMAKE_BINARY_DIR}/cli/skin.glb)
  strata_cli_test(anim_skin_bad_drift_bound 2 "error: strata-anim skin: --drift-bound expects a number >= 0"
    $<TARGET_FILE:strata-anim> skin --anim /nonexistent/seq --bones 4 --method p2p --model lbs --drift-bound -1 --out ${CMAKE_BINARY_DIR}/cli/skin.glb)
endif()
if(STRATA_BUILD_TOOLS)
  # Option errors of strata-anim are usage errors (exit 2) like vkbench's (issue 15; these
  # tests pinned exit 1 before); --version, --opt=value, unknown options and commands.
  strata_cli_test(anim_version 0 "strata-anim 0\\.[0-9]+\\.[0-9]+ \\(" $<TARGET_FILE:strata-anim> --version)
  strata_cli_test(anim_opt_equals_value 1 "error: /nonexistent/seq: not a folder of OBJ frames"
    $<TARGET_FILE:strata-anim> info --anim=/nonexistent/seq)
  strata_cli_test(anim_unknown_option 2 "error: --bogus: unknown option \\(see --help\\)"
    $<TARGET_FILE:strata-anim> info --anim /nonexistent/seq --bogus 3)
  strata_cli_test(anim_unknown_command 2 "error: command line: unknown command 'bogus'" $<TARGET_FILE:strata-anim> bogus)
  strata_cli_test(anim_no_command 2 "error: command line: no command given" $<TARGET_FILE:strata-anim>)
  strata_cli_test(anim_missing_value 2 "error: command line: --anim: 1 required DIR\\|FILE missing"
    $<TARGET_FILE:strata-anim> info --anim)
  strata_cli_test(anim_help 0 "usage: strata-anim \\[OPTIONS\\] \\[SUBCOMMAND\\].*info.*segment.*skin"
    $<TARGET_FILE:strata-anim> --help)
  strata_cli_test(anim_segment_bad_h 2 "error: --h: expected numbers in \\[0, 1\\]"
    $<TARGET_FILE:strata-anim> segment --anim /nonexistent/seq --h 2)
  # Every strata-anim command has --help (exit 0, usage on stdout).
  set(anim_commands info skin play segment)
  if(STRATA_BUILD_GPU)
    list(APPEND anim_commands render)  # built with the GPU passes only
  endif()
  foreach(cmd ${anim_commands})
    strata_cli_test(anim_${cmd}_help 0 "usage: strata-anim ${cmd}" $<TARGET_FILE:strata-anim> ${cmd} --help)
  endforeach()
  strata_cli_test(anim_skin_bad_transforms 2 "error: strata-anim skin: --transforms expects rigid or affine, got 'shear'"
    $<TARGET_FILE:strata-anim> skin --anim /nonexistent/seq --bones 4 --method rest --model lbs --transforms shear --out ${CMAKE_BINARY_DIR}/cli/skin.glb)
  strata_cli_test(anim_skin_dqs_affine 2 "error: strata-anim skin: --transforms affine applies to --model lbs only"
    $<TARGET_FILE:strata-anim> skin --anim /nonexistent/seq --bones 4 --method rest --model dqs --transforms affine --out ${CMAKE_BINARY_DIR}/cli/skin.glb)
  strata_cli_test(anim_skin_bad_tolerance 2 "error: strata-anim skin: --tolerance expects a number >= 0"
    $<TARGET_FILE:strata-anim> skin --anim /nonexistent/seq --bones 4 --method rest --model lbs --tolerance -1 --out ${CMAKE_BINARY_DIR}/cli/skin.glb)
endif()
if(STRATA_BUILD_TOOLS AND EXISTS ${STRATA_TEST_DATA_DIR}/anim/horse-gallop)
  # The Khronos glTF validator on the skin export (skipped when node/gltf-validator are absent).
  add_test(NAME cli.anim_skin_gltf_validator
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/validate_skin_gltf.sh $<TARGET_FILE:strata-anim>
            ${STRATA_TEST_DATA_DIR}/anim/horse-gallop ${CMAKE_BINARY_DIR}/cli/gltf_validator ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli.anim_skin_gltf_validator PROPERTIES LABELS "cli;data" SKIP_RETURN_CODE 77)
endif()
if(STRATA_BUILD_TOOLS AND STRATA_BUILD_GPU AND EXISTS ${STRATA_TEST_DATA_DIR}/anim/pcow)
  # Real data: segment pcow and render its segments through the engine.
  strata_cli_test(anim_segment_png_pcow 0 "rendered 2 PNG frames"
    $<TARGET_FILE:strata-anim> segment --anim ${STRATA_TEST_DATA_DIR}/anim/pcow --clusters 8 --h 0.2 --frames 0,100
    --poses 120 --out ${CMAKE_BINARY_DIR}/cli/pcow_seg/seg.json --png ${CMAKE_BINARY_DIR}/cli/pcow_seg)
  set_tests_properties(cli.anim_segment_png_pcow PROPERTIES LABELS "data")
  # Issue 16: a 40K-vertex animation with many segments rendered (each segment mesh holds only
  # its own vertices; before, every segment copied all of them and the storage went over the limit).
  strata_cli_test(anim_segment_png_subdivided 0 "rendered 2 PNG frames"
    $<TARGET_FILE:strata-anim> segment --anim ${STRATA_TEST_DATA_DIR}/anim/pcow --subdivide-to 40000 --clusters 30
    --h 0.002 --frames 0,20 --poses 40 --out ${CMAKE_BINARY_DIR}/cli/pcow_seg_sub/seg.json
    --png ${CMAKE_BINARY_DIR}/cli/pcow_seg_sub)
  set_tests_properties(cli.anim_segment_png_subdivided PROPERTIES LABELS "data")
endif()
if(STRATA_BUILD_TOOLS AND EXISTS ${STRATA_TEST_DATA_DIR}/anim/pcow)
  # Issue 16: segment prints the boundary clean-up with border length per area before -> after.
  strata_cli_test(anim_segment_boundary_cleanup 0
    "boundary clean-up: .*h=0\\.2: [0-9]+ -> [0-9]+ segments, border/area [0-9.]+ -> [0-9.]+, [0-9]+ vertices moved"
    $<TARGET_FILE:strata-anim> segment --anim ${STRATA_TEST_DATA_DIR}/anim/pcow --clusters 8 --h 0.2 --poses 40
    --out ${CMAKE_BINARY_DIR}/cli/pcow_seg_clean.json)
  set_tests_properties(cli.anim_segment_boundary_cleanup PROPERTIES LABELS "cli;data")
endif()
if(STRATA_BUILD_GPU AND STRATA_BUILD_TOOLS)
  # Device choice by name substring, by option and by $STRATA_DEVICE.
  strata_cli_test(vkbench_device_missing 1 "error: no Vulkan 1.3 device whose name contains 'nosuchgpu' \\(found: "
    ${VKB} --device nosuchgpu --list)
  add_test(NAME cli.vkbench_device_env COMMAND ${CMAKE_COMMAND} -E env STRATA_DEVICE=nosuchgpu
    ${CMAKE_COMMAND} "-DCMD=${VKB};--list" -DEXPECT_RC=1 "-DEXPECT_OUTPUT=contains 'nosuchgpu'"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_cli.cmake)
  set_tests_properties(cli.vkbench_device_env PROPERTIES LABELS cli ENVIRONMENT "XDG_RUNTIME_DIR=${CMAKE_BINARY_DIR}/xdg")
endif()

if(STRATA_BUILD_VIEWER AND TARGET strata-view)
  add_subdirectory(viewer)
endif()
