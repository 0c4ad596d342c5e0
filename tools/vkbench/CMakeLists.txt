add_executable(vkbench main.cpp bench.cpp charts.cpp frame_bench.cpp)
target_link_libraries(vkbench PRIVATE strata_passes)
target_compile_options(vkbench PRIVATE ${STRATA_WARNINGS})
install(TARGETS vkbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
