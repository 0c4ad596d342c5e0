find_package(GTest REQUIRED)
include(GoogleTest)

# Every test carries a label: unit (CPU, fast), gpu (lavapipe, validation on),
# image (golden image diffs), data (../shared/data, skipped when absent), embed.
set(STRATA_TEST_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Real data (shared/data)")

add_executable(strata_unit_tests
  unit/test_obj.cpp
  unit/test_graph.cpp
)
target_link_libraries(strata_unit_tests PRIVATE strata_core GTest::gtest_main)
target_compile_definitions(strata_unit_tests PRIVATE
  STRATA_SOURCE_DIR="${CMAKE_SOURCE_DIR}" STRATA_TEST_DATA_DIR="${STRATA_TEST_DATA_DIR}")
gtest_discover_tests(strata_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/anim/CMakeLists.txt)
  add_subdirectory(anim)
endif()
