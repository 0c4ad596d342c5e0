# What the command-line tools share: CLI11 (Debian libcli11-dev), the version string
# (git describe at configure time) and the exit-code rule (cli_support.h).
find_package(CLI11 2.1 CONFIG REQUIRED)
find_package(Git QUIET)
set(STRATA_GIT_DESCRIBE "")
if(GIT_FOUND AND EXISTS ${CMAKE_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --tags --always --dirty
                  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE STRATA_GIT_DESCRIBE
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE describe_rc)
  if(NOT describe_rc EQUAL 0)
    set(STRATA_GIT_DESCRIBE "")
  endif()
endif()
if(STRATA_GIT_DESCRIBE STREQUAL "")
  set(STRATA_VERSION_STRING "${PROJECT_VERSION} (not a git checkout)")
else()
  set(STRATA_VERSION_STRING "${PROJECT_VERSION} (git ${STRATA_GIT_DESCRIBE})")
endif()
message(STATUS "strata tools version: ${STRATA_VERSION_STRING}")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/strata_version.h @ONLY)
add_library(strata_cli INTERFACE)
target_include_directories(strata_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(strata_cli INTERFACE CLI11::CLI11 strata_core)
