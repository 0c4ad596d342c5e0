# ctest driver: the ABI of libstrata.so is what its headers promise (cmake/strata.map).
#  - every defined dynamic symbol is in the namespace strata (or is the type information,
#    virtual table, thunk or guard variable of something there): no third-party code
#    (tinygltf, stb, nlohmann::json, Eigen), no std:: template instantiation, and no internal:
#    each exported name is declared in an installed header (HEADER_DIRS);
#  - the public API an embedding program uses is there (the examples' calls, strata::Error's
#    type information for catch);
#  - SONAME libstrata.so.<SOVERSION>; NEEDED only system libraries (no glslang, no static
#    helper library leaked into the link).
cmake_minimum_required(VERSION 3.25)
foreach(v LIB NM READELF SOVERSION)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "${v} not set")
  endif()
endforeach()
execute_process(COMMAND ${NM} -D -C --defined-only ${LIB} OUTPUT_VARIABLE syms RESULT_VARIABLE r)
if(r)
  message(FATAL_ERROR "nm -D ${LIB} failed: ${r}")
endif()
string(REPLACE "\n" ";" lines "${syms}")
set(bad)
set(count 0)
foreach(line ${lines})
  # "<address> <type> <name>"
  if(NOT line MATCHES "^[0-9a-f]+ [A-Za-z] (.*)$")
    continue()
  endif()
  set(name "${CMAKE_MATCH_1}")
  math(EXPR count "${count} + 1")
  if(NOT name MATCHES "^(strata::|typeinfo for strata::|typeinfo name for strata::|vtable for strata::|VTT for strata::|non-virtual thunk to strata::|virtual thunk to strata::|guard variable for strata::)")
    list(APPEND bad "${name}")
  endif()
endforeach()
if(bad)
  list(LENGTH bad nbad)
  list(SUBLIST bad 0 40 shown)
  string(REPLACE ";" "\n  " shown "${shown}")
  message(FATAL_ERROR "${LIB}: ${nbad} of ${count} exported symbols are outside the namespace strata, e.g.:\n  ${shown}")
endif()
# No internal: every exported name is declared in an installed header (the leaf name of each
# function or variable, found as a whole word in the headers of HEADER_DIRS).
if(DEFINED HEADER_DIRS)
  set(headers "")
  foreach(d ${HEADER_DIRS})
    file(GLOB_RECURSE hs ${d}/*.h)
    foreach(h ${hs})
      file(READ ${h} text)
      string(APPEND headers "${text}\n")
    endforeach()
  endforeach()
  set(internal)
  set(leaves_seen)
  foreach(line ${lines})
    if(NOT line MATCHES "^[0-9a-f]+ [A-Za-z] (strata::.*)$")
      continue()  # type information, virtual tables, thunks, guards: of a class checked below
    endif()
    string(REGEX REPLACE "\\(.*" "" base "${CMAKE_MATCH_1}")
    string(REPLACE "[abi:cxx11]" "" base "${base}")
    string(REGEX MATCH "[A-Za-z_][A-Za-z0-9_]*$" leaf "${base}")
    if(NOT leaf OR leaf MATCHES "^operator" OR leaf IN_LIST leaves_seen)
      continue()
    endif()
    list(APPEND leaves_seen ${leaf})
    if(NOT headers MATCHES "[^A-Za-z0-9_]${leaf}[^A-Za-z0-9_]")
      list(APPEND internal "${base}")
    endif()
  endforeach()
  if(internal)
    string(REPLACE ";" "\n  " internal "${internal}")
    message(FATAL_ERROR "${LIB}: exported but declared in no installed header (make it internal: an anonymous namespace):\n  ${internal}")
  endif()
endif()
if(count LESS 100)
  message(FATAL_ERROR "${LIB}: only ${count} exported symbols: the public API is missing")
endif()
# What the examples and the embed test call, and what a catch needs.
foreach(required
    "strata::gpu::Context::Context(strata::gpu::ContextOptions const&)"
    "strata::gpu::registerShader("
    "strata::gpu::GraphExecutor::run("
    "strata::graph::Graph::"
    "strata::builtinScene("
    "strata::writePng("
    "strata::passes::SceneGpu::SceneGpu("
    "strata::passes::Frame::"
    "typeinfo for strata::Error")
  string(FIND "${syms}" "${required}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${LIB}: the public API symbol ${required}... is not exported")
  endif()
endforeach()

execute_process(COMMAND ${READELF} -d ${LIB} OUTPUT_VARIABLE dyn RESULT_VARIABLE r)
if(r)
  message(FATAL_ERROR "readelf -d ${LIB} failed: ${r}")
endif()
if(NOT dyn MATCHES "SONAME\\)[ \t]+Library soname: \\[libstrata\\.so\\.${SOVERSION}\\]")
  message(FATAL_ERROR "${LIB}: SONAME is not libstrata.so.${SOVERSION}:\n${dyn}")
endif()
string(REGEX MATCHALL "Shared library: \\[[^]]+\\]" needed "${dyn}")
foreach(n ${needed})
  if(NOT n MATCHES "\\[(libvulkan|libstdc\\+\\+|libm|libgcc_s|libc|libdl|libpthread|libasan|libubsan|ld-linux[-a-z0-9_]*)\\.so")
    message(FATAL_ERROR "${LIB}: unexpected dependency ${n} (the link interface must hold system libraries only)")
  endif()
endforeach()
message(STATUS "${LIB}: ${count} exported symbols, all in the namespace strata; ${needed}")
