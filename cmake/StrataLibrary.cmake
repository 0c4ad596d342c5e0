# strata_library(TARGET): what every strata library (core, anim, gpu, shaders, passes) shares.
#
# - Position-independent code and hidden inline functions (-fvisibility-inlines-hidden): the
#   same object files make the static archive (libstrata_<name>.a, the build tree's tests and
#   tools link those) and, with STRATA_SHARED, the one shared library libstrata.so
#   (cmake/StrataShared.cmake), so nothing is compiled twice.
# - The target is recorded in the global property STRATA_LIBRARY_TARGETS: libstrata.so is
#   linked from the objects of every target listed there.
# - Installed as a static archive in the export set strataStaticTargets (component
#   strata_static). With STRATA_SHARED the static archives are not part of the default install
#   (EXCLUDE_FROM_ALL): `cmake --install build --component strata_static` adds them.
function(strata_library target)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON VISIBILITY_INLINES_HIDDEN ON)
  set_property(GLOBAL APPEND PROPERTY STRATA_LIBRARY_TARGETS ${target})
  install(TARGETS ${target} EXPORT strataStaticTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT strata_static ${STRATA_STATIC_INSTALL_EXCLUDE})
endfunction()

# STRATA_SPLIT_DEBUG (default on; off in sanitizer builds, whose reports want the line tables
# in place): strata_split_debug(TARGET) moves the debug information of a shared library or
# program to <file>.debug beside it (compressed; gdb finds it through .gnu_debuglink) after
# each link, and installs that file only with `cmake --install build --component strata_debug`:
# the default install carries no debug information (docs/EMBEDDING.md, *Installed size*).
if(STRATA_SANITIZE OR STRATA_FUZZ)
  set(_strata_split_debug_default OFF)
else()
  set(_strata_split_debug_default ON)
endif()
option(STRATA_SPLIT_DEBUG "Debug information of libstrata.so and the tools in separate .debug files" ${_strata_split_debug_default})
if(STRATA_SPLIT_DEBUG AND (NOT CMAKE_OBJCOPY OR NOT CMAKE_READELF))
  message(FATAL_ERROR "STRATA_SPLIT_DEBUG needs objcopy and readelf (binutils); or configure with -DSTRATA_SPLIT_DEBUG=OFF")
endif()
function(strata_split_debug target)
  if(NOT STRATA_SPLIT_DEBUG)
    return()
  endif()
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DFILE=$<TARGET_FILE:${target}> -DOBJCOPY=${CMAKE_OBJCOPY} -DREADELF=${CMAKE_READELF}
            -P ${PROJECT_SOURCE_DIR}/cmake/split_debug.cmake
    COMMENT "${target}: debug information -> $<TARGET_FILE_NAME:${target}>.debug"
    VERBATIM)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "EXECUTABLE")
    set(dir ${CMAKE_INSTALL_BINDIR})
  else()
    set(dir ${CMAKE_INSTALL_LIBDIR})
  endif()
  install(FILES $<TARGET_FILE:${target}>.debug DESTINATION ${dir} COMPONENT strata_debug EXCLUDE_FROM_ALL)
endfunction()
