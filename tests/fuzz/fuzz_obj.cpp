// libFuzzer target: the OBJ parser (engine/scene/obj.cpp).
#include "fuzz_common.h"
#include "scene/obj.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  strata::fuzz::expectLoadOrRefusal([&] { strata::parseObj(text, "fuzz.obj"); });
  return 0;
}
