find_package(GTest REQUIRED)
include(GoogleTest)

# Every test carries a label: unit (CPU, fast), gpu (lavapipe, validation on),
# image (golden image diffs), data (../shared/data, skipped when absent), embed.
set(STRATA_TEST_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Real data (shared/data)")

add_executable(strata_unit_tests
  unit/test_obj.cpp
  unit/test_graph.cpp
  unit/test_scene.cpp
)
target_link_libraries(strata_unit_tests PRIVATE strata_core GTest::gtest_main)
target_compile_definitions(strata_unit_tests PRIVATE
  STRATA_SOURCE_DIR="${CMAKE_SOURCE_DIR}" STRATA_TEST_DATA_DIR="${STRATA_TEST_DATA_DIR}")
gtest_discover_tests(strata_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/anim/CMakeLists.txt)
  add_subdirectory(anim)
endif()

if(STRATA_BUILD_GPU)
  add_executable(strata_gpu_tests
    gpu/test_gpu_core.cpp
    gpu/test_zbuffer.cpp
  )
  target_include_directories(strata_gpu_tests PRIVATE gpu)
  target_link_libraries(strata_gpu_tests PRIVATE strata_passes GTest::gtest_main)
  target_compile_definitions(strata_gpu_tests PRIVATE
    STRATA_SOURCE_DIR="${CMAKE_SOURCE_DIR}" STRATA_TEST_DATA_DIR="${STRATA_TEST_DATA_DIR}")
  gtest_discover_tests(strata_gpu_tests PROPERTIES LABELS gpu DISCOVERY_TIMEOUT 60
    ENVIRONMENT "XDG_RUNTIME_DIR=${CMAKE_BINARY_DIR}/xdg")
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/xdg)
endif()

if(STRATA_BUILD_GPU AND STRATA_BUILD_TOOLS)
  add_executable(strata_image_tests image/test_golden.cpp ${CMAKE_SOURCE_DIR}/tools/vkbench/bench.cpp)
  target_include_directories(strata_image_tests PRIVATE gpu ${CMAKE_SOURCE_DIR}/tools/vkbench)
  target_link_libraries(strata_image_tests PRIVATE strata_passes GTest::gtest_main)
  target_compile_definitions(strata_image_tests PRIVATE STRATA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(strata_image_tests PROPERTIES LABELS image DISCOVERY_TIMEOUT 60
    ENVIRONMENT "XDG_RUNTIME_DIR=${CMAKE_BINARY_DIR}/xdg")
endif()

if(STRATA_BUILD_GPU)
  add_test(NAME embed.find_package
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
            -DWORK_DIR=${CMAKE_BINARY_DIR}/embed_test -P ${CMAKE_CURRENT_SOURCE_DIR}/embed/run_embed_test.cmake)
  set_tests_properties(embed.find_package PROPERTIES LABELS embed TIMEOUT 600
    ENVIRONMENT "XDG_RUNTIME_DIR=${CMAKE_BINARY_DIR}/xdg")
endif()
