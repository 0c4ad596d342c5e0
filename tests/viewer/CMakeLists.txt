# strata-view tests (label viewer). The GPU-free part (camera control, script, camera spec)
# runs everywhere; the window tests run under xvfb-run -a with lavapipe and are skipped with
# a message when xvfb-run is missing.
add_executable(strata_viewer_unit_tests test_view_core.cpp)
target_link_libraries(strata_viewer_unit_tests PRIVATE strata_view_core GTest::gtest_main)
# One ctest entry (gtest_discover_tests takes a single label).
add_test(NAME viewer_unit COMMAND strata_viewer_unit_tests)
set_tests_properties(viewer_unit PROPERTIES LABELS "unit;viewer")

find_program(XVFB_RUN xvfb-run)
foreach(mode match panel switch lifecycle anim trim trimswitch)
  add_test(NAME viewer_${mode}
    COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DVIEWER=$<TARGET_FILE:strata-view> -DVKBENCH=$<TARGET_FILE:vkbench>
            -DXVFB_RUN=${XVFB_RUN} -DIMGUI=${STRATA_VIEWER_IMGUI}
            -DDATA=${STRATA_TEST_DATA_DIR} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${mode}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_viewer_test.cmake)
  set_tests_properties(viewer_${mode} PROPERTIES LABELS "viewer;gpu" TIMEOUT 300
    SKIP_REGULAR_EXPRESSION "SKIP: "
    FAIL_REGULAR_EXPRESSION "\\[vulkan (warning|error)\\];strata-view: leak"
    # Synchronization validation too: frames in flight, the acquire / present chain, the blit.
    ENVIRONMENT "XDG_RUNTIME_DIR=${CMAKE_BINARY_DIR}/xdg;VK_LAYER_ENABLES=VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT"
    RESOURCE_LOCK xvfb)  # xvfb-run -a started twice at once can pick the same display
endforeach()
set_tests_properties(viewer_anim PROPERTIES LABELS "viewer;gpu;data")  # ../shared/data/anim/cylinder

# Bad input: one message naming the file (or option) and the problem, exit 1, before any
# window opens (these need no display).
function(viewer_cli_test name regex)
  add_test(NAME cli.${name}
    COMMAND ${CMAKE_COMMAND} "-DCMD=${ARGN}" -DEXPECT_RC=1 "-DEXPECT_OUTPUT=${regex}"
            -P ${CMAKE_SOURCE_DIR}/tests/tools/check_cli.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS "cli;viewer" ENVIRONMENT "DISPLAY=")
endfunction()
set(VIEW $<TARGET_FILE:strata-view>)
viewer_cli_test(view_bad_script "strata-view: .*bad_script.txt:2: unknown command 'spin'"
  ${VIEW} builtin:default --script ${CMAKE_CURRENT_SOURCE_DIR}/bad_script.txt)
viewer_cli_test(view_missing_model "strata-view: /nonexistent/model.glb: cannot open file" ${VIEW} /nonexistent/model.glb)
viewer_cli_test(view_unknown_method "strata-view: --methods: unknown method 'zbuf'" ${VIEW} builtin:default --methods zbuf)
viewer_cli_test(view_bad_effect "strata-view: --effect: unknown effect 'glow'" ${VIEW} builtin:default --effect glow)
viewer_cli_test(view_bad_camera "strata-view: --camera: camera eye: expected three numbers" ${VIEW} builtin:default
  --camera eye=1,2)
viewer_cli_test(view_p2p_refused "strata-view: --method p2p: pose-to-pose fits" ${VIEW} --anim /nonexistent
  --method p2p)
viewer_cli_test(view_no_display "strata-view: cannot initialise GLFW \\(.*no display\\? set DISPLAY" ${VIEW} builtin:default)
viewer_cli_test(vkbench_bad_camera_file "vkbench: error: /nonexistent/camera.txt: cannot read a camera spec"
  $<TARGET_FILE:vkbench> --camera @/nonexistent/camera.txt --no-accuracy)
