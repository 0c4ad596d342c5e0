# libFuzzer targets of the loaders (STRATA_FUZZ=ON, clang only). tools/setup/fuzz.sh
# builds them into build-fuzz/ and runs each for a fixed budget; see README.md here.
foreach(t obj ply gltf scene anim)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  if(t STREQUAL "anim")
    target_link_libraries(fuzz_${t} PRIVATE strata_anim)
  else()
    target_link_libraries(fuzz_${t} PRIVATE strata_core)
  endif()
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
