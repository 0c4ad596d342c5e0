cmake_minimum_required(VERSION 3.25)
project(strata VERSION 0.1.0 LANGUAGES CXX)

# strata: a Vulkan 1.3 multi-fragment rendering engine built around a render graph.
# One build; the options below choose what is built beside the engine library.
option(STRATA_BUILD_GPU "Build the Vulkan layer, passes and GPU tools (needs Vulkan, glslang)" ON)
option(STRATA_BUILD_TOOLS "Build vkbench and the other command-line tools" ON)
option(STRATA_BUILD_TESTS "Build the test suite (GoogleTest, CTest)" ON)
option(STRATA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STRATA_FUZZ "Build the libFuzzer targets of the loaders (clang; CPU libraries only)" OFF)
# libstrata.so beside the static archives, from the same object files (cmake/StrataShared.cmake);
# with it the install holds the shared library and the archives only on request
# (docs/EMBEDDING.md, *Shared or static*).
option(STRATA_SHARED "Build and install the shared library libstrata.so (the static archives: install --component strata_static)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)

# Sanitizers. -fsanitize=undefined leaves out float-cast-overflow in GCC: name it, since a
# double too large for a float or an int is exactly what bad input brings. The flags are
# kept in STRATA_SANITIZE_FLAGS and exported with the installed targets (strata_core's
# INTERFACE link options), so a program that links strata from an install links the runtimes.
set(STRATA_SANITIZE_FLAGS "")
if(STRATA_SANITIZE OR STRATA_FUZZ)
  set(STRATA_SANITIZE_FLAGS -fsanitize=address,undefined,float-cast-overflow)
  add_compile_options(${STRATA_SANITIZE_FLAGS} -fno-omit-frame-pointer)
  add_link_options(${STRATA_SANITIZE_FLAGS})
endif()
if(STRATA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "STRATA_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Coverage instrumentation for every library; a finding aborts (no recovery from UB).
  add_compile_options(-fsanitize=fuzzer-no-link -fno-sanitize-recover=all)
  set(STRATA_BUILD_GPU OFF CACHE BOOL "" FORCE)
  set(STRATA_BUILD_TOOLS OFF CACHE BOOL "" FORCE)
  set(STRATA_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(STRATA_SHARED OFF CACHE BOOL "" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_path(GLM_INCLUDE_DIR glm/glm.hpp REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)

find_package(Vulkan 1.3 REQUIRED)  # headers for the graph core; loader for the GPU layer
if(STRATA_BUILD_GPU)
  find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
endif()

# strata-view, the GLFW viewer: on when GLFW 3.3 is found (Debian libglfw3-dev); the library
# and the other tools build without it (and without X).
find_package(glfw3 3.3 QUIET)
option(STRATA_BUILD_VIEWER "Build strata-view, the GLFW viewer (needs GLFW 3.3)" ${glfw3_FOUND})
if(STRATA_BUILD_VIEWER AND NOT glfw3_FOUND)
  message(FATAL_ERROR "STRATA_BUILD_VIEWER is ON but GLFW 3.3 was not found (Debian: libglfw3-dev)")
endif()
if(STRATA_BUILD_VIEWER AND NOT STRATA_BUILD_GPU)
  set(STRATA_BUILD_VIEWER OFF)
endif()

# Warnings are errors in our own code only (STRATA_WARNINGS is set on strata's own targets,
# never on the third-party headers, which are included as SYSTEM).
option(STRATA_WERROR "Treat warnings in strata's own code as errors" ON)
set(STRATA_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wno-missing-field-initializers)
if(STRATA_WERROR)
  list(APPEND STRATA_WARNINGS -Werror)
endif()

# Render-graph checks: a pass's execute callback that asks the PassContext for a resource its
# setup did not declare is refused (strata::Error naming the pass and the resource). On in
# Debug builds and whenever the tests are built; the cost is one scan of the pass's
# declarations per lookup while recording.
if(CMAKE_BUILD_TYPE STREQUAL "Debug" OR STRATA_BUILD_TESTS)
  set(_strata_graph_checks_default ON)
else()
  set(_strata_graph_checks_default OFF)
endif()
option(STRATA_GRAPH_CHECKS "Refuse undeclared resource accesses in render-graph passes" ${_strata_graph_checks_default})

# Install components: strata_devel (headers, CMake package, GLSL, examples, docs),
# strata_shared (libstrata.so), strata_static (the archives: part of the default install only
# without STRATA_SHARED), strata_debug (the separate debug information of libstrata.so and the tools, on request);
# the tools are in the default component.
if(STRATA_SHARED)
  set(STRATA_STATIC_INSTALL_EXCLUDE EXCLUDE_FROM_ALL)
else()
  set(STRATA_STATIC_INSTALL_EXCLUDE)
endif()
include(cmake/StrataLibrary.cmake)  # strata_library(): PIC objects, hidden inlines, install
if(STRATA_BUILD_GPU)
  include(cmake/StrataAbi.cmake)  # the storage ABI headers (GPU layer, passes, shaders)
endif()
add_subdirectory(engine)
if(STRATA_BUILD_GPU AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/passes/CMakeLists.txt)
  add_subdirectory(shaders)
  add_subdirectory(passes)
endif()
if(STRATA_SHARED)
  include(cmake/StrataShared.cmake)  # libstrata.so from the objects of the libraries above
endif()
if(STRATA_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(STRATA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STRATA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# --- package config: find_package(strata) from an installed tree -------------------
include(CMakePackageConfigHelpers)
set(STRATA_INSTALL_GLSLDIR ${CMAKE_INSTALL_DATADIR}/strata/glsl)
set(STRATA_INSTALL_EXAMPLESDIR ${CMAKE_INSTALL_DATADIR}/strata/examples)
configure_package_config_file(cmake/strataConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/strataConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/strata
  PATH_VARS STRATA_INSTALL_GLSLDIR STRATA_INSTALL_EXAMPLESDIR)
# The embedding API (issue 13): strata_add_shaders() here too, for in-tree users; the public
# headers of include/strata/, the GLSL includes, the examples and the docs installed.
set(STRATA_GLSL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders/include)
include(cmake/StrataShaders.cmake)
set(_dev COMPONENT strata_devel)
install(FILES cmake/StrataShaders.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/strata ${_dev})
install(DIRECTORY include/strata/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/strata ${_dev} FILES_MATCHING PATTERN "*.h")
install(DIRECTORY shaders/include/ DESTINATION ${STRATA_INSTALL_GLSLDIR} ${_dev} FILES_MATCHING PATTERN "*.glsl")
install(FILES shaders/resolve.glsl DESTINATION ${STRATA_INSTALL_GLSLDIR} ${_dev})
install(DIRECTORY examples/ DESTINATION ${STRATA_INSTALL_EXAMPLESDIR} ${_dev})
install(FILES engine/graph/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} ${_dev} RENAME GRAPH.md)
install(FILES passes/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} ${_dev} RENAME PASSES.md)
install(FILES docs/EMBEDDING.md DESTINATION ${CMAKE_INSTALL_DOCDIR} ${_dev})
install(FILES assets/scenes/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} ${_dev} RENAME SCENES.md)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/strataConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/strataConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/strataConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/strata ${_dev})
# The two flavours' targets (strataConfig.cmake includes one): the static archives, and with
# STRATA_SHARED libstrata.so (cmake/StrataShared.cmake installs its export set).
install(EXPORT strataStaticTargets NAMESPACE strata:: FILE strataStaticTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/strata COMPONENT strata_static ${STRATA_STATIC_INSTALL_EXCLUDE})
