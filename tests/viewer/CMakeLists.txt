# strata-view tests (label viewer). The GPU-free part (camera control, script, camera spec)
# runs everywhere; the window tests run under xvfb-run -a with lavapipe and are skipped with
# a message when xvfb-run is missing.
add_executable(strata_viewer_unit_tests test_view_core.cpp)
target_link_libraries(strata_viewer_unit_tests PRIVATE strata_view_core GTest::gtest_main)
# One ctest entry (gtest_discover_tests takes a single label).
add_test(NAME viewer_unit COMMAND strata_viewer_unit_tests)
set_tests_properties(viewer_unit PROPERTIES LABELS "unit;viewer")

find_program(XVFB_RUN xvfb-run)
foreach(mode match panel switch lifecycle anim)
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
