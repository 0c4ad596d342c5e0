# STRATA_SHARED: one shared library, libstrata.so, linked from the object files of the static
# libraries (strata_library() in cmake/StrataLibrary.cmake records them): nothing is compiled
# twice, the build tree's tests and tools keep linking the static archives, and the install
# gets the shared library.
#
# - SONAME libstrata.so.<major>.<minor> (0.x: a minor version may change the ABI, as the
#   package version file says: SameMinorVersion), file libstrata.so.<version>.
# - Exported symbols: cmake/strata.map (the namespace strata and its type information and
#   virtual tables; everything else local), inline functions hidden. -Wl,--no-undefined: the
#   library names every library it needs.
# - Link interface: only what the installed headers use (nlohmann_json, Vulkan, Eigen, the
#   sanitizer link options of a sanitizer build). The embedded SPIR-V (strata_shaders) and the
#   header-only third-party code compiled in (tinygltf, stb) are inside the library and appear
#   nowhere in its interface.
# - STRATA_SPLIT_DEBUG: the debug information in libstrata.so.<version>.debug, installed
#   only with --component strata_debug (strata_split_debug(), cmake/StrataLibrary.cmake).
get_property(_strata_objects_of GLOBAL PROPERTY STRATA_LIBRARY_TARGETS)
set(_strata_objects)
foreach(t ${_strata_objects_of})
  list(APPEND _strata_objects $<TARGET_OBJECTS:${t}>)
endforeach()
add_library(strata_shared SHARED ${_strata_objects})
add_library(strata::strata ALIAS strata_shared)
set_target_properties(strata_shared PROPERTIES
  OUTPUT_NAME strata
  EXPORT_NAME strata
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  LINKER_LANGUAGE CXX
  LINK_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/strata.map)
target_link_options(strata_shared PRIVATE -Wl,--version-script=${CMAKE_CURRENT_LIST_DIR}/strata.map)
if(NOT STRATA_SANITIZE_FLAGS)
  target_link_options(strata_shared PRIVATE -Wl,--no-undefined)
endif()

# The usage requirements of the static libraries, for one library.
target_include_directories(strata_shared INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/engine>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/strata>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(strata_shared SYSTEM INTERFACE $<BUILD_INTERFACE:${GLM_INCLUDE_DIR}>)
target_link_libraries(strata_shared PUBLIC nlohmann_json::nlohmann_json Vulkan::Headers)
if(TARGET strata_anim)
  target_link_libraries(strata_shared PUBLIC Eigen3::Eigen)
endif()
if(TARGET strata_gpu)
  target_link_libraries(strata_shared PUBLIC Vulkan::Vulkan)
  target_include_directories(strata_shared INTERFACE $<BUILD_INTERFACE:${STRATA_GENERATED_DIR}>)
  if(STRATA_SANITIZE)
    target_link_libraries(strata_shared PRIVATE ${CMAKE_DL_LIBS})
  endif()
endif()
if(TARGET strata_passes)
  target_include_directories(strata_shared INTERFACE
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/passes>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/strata/passes>)
endif()
if(STRATA_SANITIZE_FLAGS)
  target_link_options(strata_shared INTERFACE ${STRATA_SANITIZE_FLAGS})
endif()

strata_split_debug(strata_shared)  # cmake/StrataLibrary.cmake

install(TARGETS strata_shared EXPORT strataSharedTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT strata_shared)
install(EXPORT strataSharedTargets NAMESPACE strata:: FILE strataSharedTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/strata COMPONENT strata_shared)
