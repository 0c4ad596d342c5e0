// Fixtures of the animation bad-input tests (issue 18): the refusal message of a call, a
// fresh temporary folder per test, a small OBJ frame and a minimal animated glTF to break.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"

namespace strata::testing::anim_input {
namespace fs = std::filesystem;

template <class F>
inline std::string refusal(F&& f) {
  try {
    f();
  } catch (const strata::InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("other: ") + e.what();
  }
  return "no error";
}
#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << "message: " << (msg)

inline fs::path seqDir(const std::string& name) {
  const fs::path root = fs::temp_directory_path() / "strata_bad_anim" / name;
  fs::remove_all(root);
  fs::create_directories(root);
  return root;
}
inline const char* kQuad = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0.5\nv 0.5 0.5 0.2\nf 1 2 5\nf 2 4 5\nf 4 3 5\nf 3 1 5\n";

// A two-node glTF: node 0 holds a triangle, `anim` is the "animations" array (JSON), `more`
// extra top-level members. Buffer: 3 VEC3 positions (36 bytes), 2 key times (8), 2 VEC3
// translations (24).
inline std::string animGltf(const std::string& anim, const std::string& nodeExtra = "", const std::string& more = "") {
  const std::string b64 =
      "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAAAAAAAA=";
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0)" +
         nodeExtra + R"(}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                  {"bufferView": 1, "componentType": 5126, "count": 2, "type": "SCALAR"},
                  {"bufferView": 2, "componentType": 5126, "count": 2, "type": "VEC3"}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 8},
                    {"buffer": 0, "byteOffset": 44, "byteLength": 24}],
    "buffers": [{"byteLength": 68, "uri": "data:application/octet-stream;base64,)" +
         b64 + R"("}],
    "animations": )" +
         anim + more + "}";
}
inline std::string channel(const std::string& target, const std::string& sampler) {
  return R"([{"channels": [{"sampler": 0, "target": )" + target + R"(}], "samplers": [)" + sampler + "]}]";
}
inline const std::string kTarget = R"({"node": 0, "path": "translation"})";
inline const std::string kSampler = R"({"input": 1, "output": 2, "interpolation": "LINEAR"})";
inline std::string writeGltf(const std::string& name, const std::string& text) {
  const fs::path p = seqDir("gltf_" + name) / name;  // one folder per file: ctest runs tests in parallel
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace strata::testing::anim_input
