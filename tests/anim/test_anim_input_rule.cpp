// Issue 18, defect 9: one input rule for every strata-anim command (loadAnimation): a
// folder of OBJ frames or a .gltf/.glb file.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "anim/bones.h"
#include "anim/gltf_animation.h"
#include "anim/mesh_animation.h"
#include "anim/skin_testdata.h"
#include "core/error.h"

namespace fs = std::filesystem;
using namespace strata::anim;

namespace {
template <class F>
std::string refusal(F&& f) {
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

fs::path seqDir(const std::string& name) {
  const fs::path root = fs::temp_directory_path() / "strata_bad_anim" / name;
  fs::remove_all(root);
  fs::create_directories(root);
  return root;
}
const char* kQuad = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0.5\nv 0.5 0.5 0.2\nf 1 2 5\nf 2 4 5\nf 4 3 5\nf 3 1 5\n";

// A two-node glTF: node 0 holds a triangle, `anim` is the "animations" array (JSON), `more`
// extra top-level members. Buffer: 3 VEC3 positions (36 bytes), 2 key times (8), 2 VEC3
// translations (24).
std::string animGltf(const std::string& anim, const std::string& nodeExtra = "", const std::string& more = "") {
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
std::string channel(const std::string& target, const std::string& sampler) {
  return R"([{"channels": [{"sampler": 0, "target": )" + target + R"(}], "samplers": [)" + sampler + "]}]";
}
const std::string kTarget = R"({"node": 0, "path": "translation"})";
const std::string kSampler = R"({"input": 1, "output": 2, "interpolation": "LINEAR"})";
std::string writeGltf(const std::string& name, const std::string& text) {
  const fs::path p = seqDir("gltf_" + name) / name;  // one folder per file: ctest runs tests in parallel
  std::ofstream(p) << text;
  return p.string();
}
}  // namespace

// Defect 9: every command accepts the same inputs (a folder of OBJ frames or a glTF file).
TEST(AnimInputRule, OneInputRuleForFoldersAndGltf) {
  const fs::path d = seqDir("rule") / "seq";
  fs::create_directories(d);
  std::ofstream(d / "1.obj") << kQuad;
  std::ofstream(d / "2.obj") << kQuad;
  EXPECT_EQ(loadAnimation(d.string()).poseCount(), 2);
  EXPECT_EQ(loadAnimation(writeGltf("rule.GLTF", animGltf(channel(kTarget, kSampler)))).vertexCount(), 3);
  EXPECT_HAS(refusal([&] { loadAnimation((d / "1.obj").string()); }),
             "not a folder of OBJ frames or a .gltf/.glb file");
  EXPECT_HAS(refusal([&] { loadAnimation("/nonexistent/seq"); }),
             "/nonexistent/seq: not a folder of OBJ frames or a .gltf/.glb file");
}
