# Tests of engine/anim. Every test_*.cpp here is part of one executable.
file(GLOB STRATA_ANIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(strata_anim_tests ${STRATA_ANIM_TESTS})
target_link_libraries(strata_anim_tests PRIVATE strata_anim GTest::gtest_main)
target_compile_definitions(strata_anim_tests PRIVATE
  STRATA_SOURCE_DIR="${CMAKE_SOURCE_DIR}" STRATA_TEST_DATA_DIR="${STRATA_TEST_DATA_DIR}")
# Tests named Data* read ../shared/data and skip when it is absent: label them "data".
gtest_discover_tests(strata_anim_tests TEST_FILTER "-Data*" PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
gtest_discover_tests(strata_anim_tests TEST_FILTER "Data*" PROPERTIES LABELS data DISCOVERY_TIMEOUT 60)
