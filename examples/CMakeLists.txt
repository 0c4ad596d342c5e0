# strata's embedding examples, built against an installed strata (find_package). Installed
# to share/strata/examples; tests/embed builds them from the install.
#   cmake -S share/strata/examples -B build -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build
cmake_minimum_required(VERSION 3.25)
project(strata_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(strata 0.1 REQUIRED)

# A frame from a scene file: the scene decides what is computed (passes/frame).
add_executable(frame_from_scene frame_from_scene/main.cpp)
target_link_libraries(frame_from_scene PRIVATE strata::passes)

# A custom compute pass with its own SPIR-V that reads a strata capture's storage.
add_executable(custom_pass custom_pass/main.cpp)
target_link_libraries(custom_pass PRIVATE strata::passes)
strata_add_shaders(custom_pass SOURCES custom_pass/layer_histogram.comp)
