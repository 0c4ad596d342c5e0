# A separate project that uses an installed strata through find_package, as an engine
# developer embedding the graph module would.
cmake_minimum_required(VERSION 3.25)
project(strata_embed_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(strata 0.1 REQUIRED)
add_executable(embed_example main.cpp)
target_link_libraries(embed_example PRIVATE strata::passes)
