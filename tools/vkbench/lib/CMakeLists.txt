# strata_bench: vkbench as a library (see ../CMakeLists.txt for the parts). Built with the
# tools, or for the tests alone (tests/CMakeLists.txt adds this folder when the tools are off).
if(NOT TARGET strata_cli)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../../common ${CMAKE_BINARY_DIR}/tools/common)
endif()
add_library(strata_bench STATIC
  app.cpp bench.cpp charts.cpp frame_bench.cpp options.cpp report.cpp run.cpp run_trim.cpp sweep.cpp tables.cpp)
target_include_directories(strata_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(strata_bench PUBLIC strata_passes PRIVATE strata_cli strata_anim)
target_compile_definitions(strata_bench PRIVATE
  STRATA_PLOT_CHARTS_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/../plot_charts.py"
  STRATA_ASSETS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../../assets")
target_compile_options(strata_bench PRIVATE ${STRATA_WARNINGS})
