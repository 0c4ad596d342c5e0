// libFuzzer target: the PLY parser, ascii and binary (engine/scene/ply.cpp).
#include "fuzz_common.h"
#include "scene/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  strata::fuzz::expectLoadOrRefusal([&] { strata::parsePly(bytes, "fuzz.ply"); });
  return 0;
}
