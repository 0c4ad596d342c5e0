// Issue 18: inputs that slipped through the loaders or were refused with the wrong words.
// Each case names the file and the problem (InputError), never a crash, a bad_alloc or a
// silently empty result. The table of these refusals is docs/BAD_INPUT.md.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "scene/gltf.h"
#include "scene/obj.h"
#include "scene/ply.h"
#include "scene/scene.h"

namespace fs = std::filesystem;
using strata::InputError;

namespace {
// The InputError message of f(), or "no error" / "other: ..." when it does not throw one.
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("other: ") + e.what();
  }
  return "no error";
}
fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "strata_bad_input";
  fs::create_directories(d);
  return d / name;
}
std::string write(const std::string& name, const std::string& text) {
  const fs::path p = scratch(name);
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}
#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << "message: " << (msg)

const char* kObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

std::string sceneWith(const std::string& object, const std::string& camera = "\"auto\"") {
  return std::string(R"({"meshes": {"m": {"generator": "cube"}}, "objects": [)") + object + "], \"camera\": " + camera +
         "}";
}
}  // namespace

// Defect 2: finite as a double, infinite as a float.
TEST(BadInput, SceneNumbersBeyondFloatAreRefused) {
  const auto parse = [](const std::string& json) {
    return refusal([&] { strata::parseScene(json, "big.json", "."); });
  };
  EXPECT_HAS(parse(sceneWith(R"({"mesh": "m", "translate": [1e39, 0, 0]})")),
             "big.json: objects[0].translate[0]: out of the 32-bit float range");
  EXPECT_HAS(
      parse(sceneWith(R"({"mesh": "m", "translate": [1e39, 0, 0]})", R"({"eye": [0, 0, 5], "target": [0, 0, 0]})")),
      "objects[0].translate[0]: out of the 32-bit float range");
  EXPECT_HAS(parse(sceneWith(R"({"mesh": "m"})", R"({"eye": [1e39, 0, 5], "target": [0, 0, 0]})")),
             "big.json: camera.eye[0]: out of the 32-bit float range");
  EXPECT_HAS(parse(sceneWith(R"({"mesh": "m"})", R"({"eye": [0, 0, 5], "target": [0, 0, 0], "far": 1e39})")),
             "big.json: camera.far: out of the 32-bit float range");
  // Defect 6: an object scale of 1e39 is no "singular transform".
  EXPECT_HAS(parse(sceneWith(R"({"mesh": "m", "scale": 1e39})")), "objects[0].scale: out of the 32-bit float range");
  // Each number a float, the product not.
  EXPECT_HAS(parse(sceneWith(R"({"mesh": "m", "translate": [3e38, 0, 0], "scale": 1e38})")),
             "objects[0]: the transform takes vertex");
}

TEST(BadInput, ObjCoordinateBeyondFloatIsNotAMalformedNumber) {
  const std::string e = refusal([] { strata::parseObj("v 1e39 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "big.obj"); });
  EXPECT_HAS(e, "big.obj:1: coordinate '1e39' is out of the 32-bit float range");
  EXPECT_EQ(e.find("malformed"), std::string::npos) << e;
}

TEST(BadInput, DirectoriesAreNamedAsDirectories) {
  const fs::path d = scratch("a_folder.obj");
  fs::create_directories(d);
  EXPECT_HAS(refusal([&] { strata::loadObj(d.string()); }), "a_folder.obj: is a directory, not an OBJ file");
  EXPECT_HAS(refusal([&] { strata::loadPly(d.string()); }), "a_folder.obj: is a directory, not a PLY file");
  EXPECT_HAS(refusal([&] { strata::loadGltf(d.string()); }), "a_folder.obj: is a directory, not a glTF file");
}

// Defect 3: a declared count is bounded by the bytes present, before any allocation.
TEST(BadInput, PlyCountsBoundedByTheBytesPresent) {
  const std::string head =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  EXPECT_HAS(refusal([&] { strata::parsePly(head + std::string(36, '\0'), "huge.ply"); }),
             "huge.ply: truncated PLY body: element 'vertex' declares 4000000000 entries, more than the 36 bytes");
  const std::string ascii =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 900000000\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_HAS(refusal([&] { strata::parsePly(ascii, "faces.ply"); }),
             "faces.ply: truncated PLY body: element 'face' declares 900000000");
  // A list length that is no integer (or no int) is refused, not cast.
  const std::string list =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty list float float extra\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n0 0 0 1e30\n1 0 0 0\n0 1 0 0\n3 0 1 2\n";
  EXPECT_HAS(refusal([&] { strata::parsePly(list, "list.ply"); }), "list.ply: PLY vertex 0 has a bad list length");
  const std::string big =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "1e39 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_HAS(refusal([&] { strata::parsePly(big, "big.ply"); }),
             "big.ply: PLY vertex 0 has a coordinate out of the 32-bit float range");
}

namespace {
// A one-triangle glTF with an embedded buffer, a node with `node` fields, optional extras.
std::string gltfTriangle(const std::string& node, const std::string& extra = "") {
  // 3 float VEC3 positions: (0,0,0) (1,0,0) (0,1,0), base64.
  const std::string b64 = "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA";
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0)" +
         node + R"(}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)" +
         b64 + R"("}])" + extra + "}";
}
}  // namespace

// fuzz_ply finding (tests/fuzz/regressions/ply/): a face index of 4e22 was cast to an
// integer for its message (undefined behaviour); NaN and 1.5 were cast to uint32_t.
TEST(BadInput, PlyFaceIndicesThatAreNoIntegers) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nelement face 1\nproperty list uchar double vertex_indices\nend_header\n"
                           "0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_HAS(refusal([&] { strata::parsePly(head + "3 0 1 4e22\n", "idx.ply"); }),
             "idx.ply: PLY face 0 index 4e+22 out of range (3 vertices)");
  EXPECT_HAS(refusal([&] { strata::parsePly(head + "3 0 1 nan\n", "idx.ply"); }), "PLY face 0 index nan out of range");
  EXPECT_HAS(refusal([&] { strata::parsePly(head + "3 0 1 1.5\n", "idx.ply"); }), "PLY face 0 index 1.5 out of range");
}

TEST(BadInput, GltfNodeTransforms) {
  EXPECT_NO_THROW(strata::loadGltf(write("tri.gltf", gltfTriangle(""))));
  // Defect 6: scale 1e20 is valid (a big triangle); it was "normal 0 is not finite".
  EXPECT_NO_THROW(strata::loadGltf(write("scale20.gltf", gltfTriangle(R"(, "scale": [1e20, 1e20, 1e20])"))));
  EXPECT_HAS(refusal([&] { strata::loadGltf(write("scale39.gltf", gltfTriangle(R"(, "scale": [1e39, 1, 1])"))); }),
             "scale39.gltf: node 0 scale[0] is not a finite 32-bit float");
  EXPECT_HAS(
      refusal([&] {
        strata::loadGltf(write("m39.gltf", gltfTriangle(R"(, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 1e39,0,0,1])")));
      }),
      "m39.gltf: node 0 matrix[12] is not a finite 32-bit float");
  EXPECT_HAS(
      refusal([&] {
        strata::loadGltf(write("far.gltf", gltfTriangle(R"(, "translation": [3e38, 0, 0], "scale": [1e38, 1, 1])")));
      }),
      "far.gltf: mesh 0 ('') primitive 0 vertex 1 is out of the 32-bit float range after its node transform");
}

TEST(BadInput, GltfDracoIsNamed) {
  // As in a Draco file: the accessor's data live in the extension, not in a bufferView, and
  // tinygltf used to fail first with "accessor[0] invalid bufferView".
  std::string draco = gltfTriangle(
      "",
      R"(, "extensionsUsed": ["KHR_draco_mesh_compression"], "extensionsRequired": ["KHR_draco_mesh_compression"])");
  draco.replace(draco.find("\"bufferView\": 0"), 15, "\"bufferView\": 9");
  EXPECT_HAS(refusal([&] { strata::loadGltf(write("draco.gltf", draco)); }),
             "draco.gltf: extension KHR_draco_mesh_compression is not supported");
}
