# vkbench is a library (strata_bench: lib/) and a thin main. The tests link strata_bench.
#   lib/options   the command line (CLI11)          lib/sweep   the plan (sweep points)
#   lib/run*      the runs (reference + methods)    lib/bench   one method's run and accuracy
#   lib/tables    the console tables                lib/report  JSON, CSV, PNG, dot, exit status
#   lib/charts    chart data (CSV) + plot_charts.py (matplotlib) -> SVG
#   lib/app       the whole tool behind one call
add_subdirectory(lib)

add_executable(vkbench main.cpp)
target_link_libraries(vkbench PRIVATE strata_bench)
target_compile_options(vkbench PRIVATE ${STRATA_WARNINGS})
strata_split_debug(vkbench)  # cmake/StrataLibrary.cmake
install(TARGETS vkbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES plot_charts.py DESTINATION ${CMAKE_INSTALL_DATADIR}/strata)
