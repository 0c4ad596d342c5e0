# cmake -DFILE=<linked file> -DOBJCOPY=<objcopy> -DREADELF=<readelf> -P split_debug.cmake
# strata_split_debug()'s post-link step (cmake/StrataLibrary.cmake): FILE's debug information
# to FILE.debug (compressed), FILE stripped of it and given a .gnu_debuglink to FILE.debug.
# A file that already has its .gnu_debuglink is left alone (CMake's Ninja generator runs a
# versioned library's post-build step with its symlinks, which can run again without a new
# link), so a second run never overwrites FILE.debug with the stripped file's nothing.
foreach(v FILE OBJCOPY READELF)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "split_debug.cmake: ${v} not set")
  endif()
endforeach()
execute_process(COMMAND ${READELF} -S --wide ${FILE} OUTPUT_VARIABLE sections RESULT_VARIABLE r)
if(r)
  message(FATAL_ERROR "split_debug.cmake: readelf -S ${FILE} failed (${r})")
endif()
if(sections MATCHES "\\.gnu_debuglink")
  return()
endif()
get_filename_component(dir ${FILE} DIRECTORY)
get_filename_component(name ${FILE} NAME)
foreach(step
    "--only-keep-debug;--compress-debug-sections=zlib;${FILE};${FILE}.debug"
    "--strip-debug;${FILE}"
    "--add-gnu-debuglink=${name}.debug;${FILE}")
  execute_process(COMMAND ${OBJCOPY} ${step} WORKING_DIRECTORY ${dir} RESULT_VARIABLE r)
  if(r)
    message(FATAL_ERROR "split_debug.cmake: objcopy ${step} failed (${r})")
  endif()
endforeach()
