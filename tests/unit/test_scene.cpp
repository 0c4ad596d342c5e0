// Scene files, mesh loaders and generators: good input loads, bad input gets one clear
// message naming the file and the problem.
#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <functional>

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "core/error.h"
#include "image/image.h"
#include "scene/generators.h"
#include "scene/gltf.h"
#include "scene/ply.h"
#include "scene/scene.h"

using namespace strata;
namespace fs = std::filesystem;

namespace {
const fs::path kAssimp = "/usr/share/assimp/models";

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

fs::path tempFile(const std::string& name, const std::string& content) {
  fs::path p = fs::temp_directory_path() / "strata_unit" / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

#define REQUIRE_ASSIMP_MODELS() \
  if (!fs::exists(kAssimp)) GTEST_SKIP() << "assimp-testmodels not installed (tools/setup/deps.sh installs it)"
}  // namespace

TEST(Generators, KnownCounts) {
  EXPECT_EQ(makeQuad().triangleCount(), 2u);
  EXPECT_EQ(makeCube().triangleCount(), 12u);
  EXPECT_EQ(makeParallelQuads(16, 0.1f).triangleCount(), 32u);
  EXPECT_EQ(makeTriangleSoup(100, 0.3f, 7).triangleCount(), 100u);
  EXPECT_EQ(makeTriangleSoup(10, 0.3f, 7).positions, makeTriangleSoup(10, 0.3f, 7).positions);  // seeded
  EXPECT_NE(makeTriangleSoup(10, 0.3f, 7).positions, makeTriangleSoup(10, 0.3f, 8).positions);
  const Mesh s = makeSphere(16, 8);
  EXPECT_EQ(s.triangleCount(), 16u * 8u * 2u - 2u * 16u);
  for (const auto& p : s.positions) EXPECT_NEAR(glm::length(p), 1.0f, 1e-5f);
  validateMesh(makeTorus(1.0f, 0.3f, 12, 8), "torus");
}

TEST(SceneFile, BuiltinScenesParse) {
  for (const auto& name : builtinSceneNames()) {
    const Scene s = builtinScene(name);
    EXPECT_FALSE(s.objects.empty()) << name;
    EXPECT_GT(s.triangleCount(), 0u) << name;
  }
  EXPECT_THROW(builtinScene("nope"), InputError);
}

TEST(SceneFile, BadInputIsNamedPrecisely) {
  const std::string src = "bad.json";
  auto parse = [&](const std::string& j) { return errorOf([&] { parseScene(j, src, "."); }); };
  EXPECT_NE(parse("{").find("bad.json: malformed JSON"), std::string::npos);
  EXPECT_NE(parse(R"({"meshes": {}, "objects": []})").find("meshes"), std::string::npos);
  EXPECT_NE(parse(R"({"meshes": {"c": {"generator": "cube"}}, "objects": [{"mesh": "d"}]})").find("no mesh named 'd'"),
            std::string::npos);
  EXPECT_NE(parse(R"({"meshes": {"c": {"generator": "cube"}}, "objects": [{"mesh": "c", "alpha": "x"}]})")
                .find("objects[0].alpha: expected a number"),
            std::string::npos);
  EXPECT_NE(parse(R"({"meshes": {"c": {"generator": "cube"}}, "objects": [{"mesh": "c", "alpha": 2}]})").find("[0, 1]"),
            std::string::npos);
  EXPECT_NE(parse(R"({"meshes": {"c": {"generator": "blob"}}, "objects": [{"mesh": "c"}]})").find("unknown generator"),
            std::string::npos);
  EXPECT_NE(parse(R"({"meshes": {"c": {"generator": "cube"}}, "objects": [{"mesh": "c", "colour": [1,1,1]}]})")
                .find("unknown key 'colour'"),
            std::string::npos);
  EXPECT_NE(
      parse(R"({"meshes": {"c": {"generator": "cube"}}, "objects": [{"mesh": "c", "scale": 0}]})").find("zero scale"),
      std::string::npos);
  EXPECT_NE(parse(R"({"meshes": {"c": {"obj": "missing.obj"}}, "objects": [{"mesh": "c"}]})")
                .find("missing.obj: cannot open"),
            std::string::npos);
  EXPECT_NE(
      parse(R"({"meshes": {"c": {"generator": "cube"}}, "objects": [{"mesh": "c"}], "camera": {"eye": [0, 0, 0]}})")
          .find("eye and target coincide"),
      std::string::npos);
  EXPECT_NE(parse(R"({"meshes": {"c": {"generator": "parallel_quads", "n": 1.5}}, "objects": [{"mesh": "c"}]})")
                .find("expected an integer"),
            std::string::npos);
}

TEST(SceneFile, RelativeMeshPathsResolveAgainstTheSceneFile) {
  tempFile("sub/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const fs::path scene =
      tempFile("sub/scene.json", R"({"meshes": {"t": {"obj": "tri.obj"}}, "objects": [{"mesh": "t"}]})");
  const Scene s = loadScene(scene.string());
  EXPECT_EQ(s.triangleCount(), 1u);
  EXPECT_EQ(s.meshes[0].normals.size(), 3u);
}

TEST(Ply, AsciiAndBinaryCubesLoad) {
  REQUIRE_ASSIMP_MODELS();
  const Mesh a = loadPly((kAssimp / "PLY/cube.ply").string());
  const Mesh b = loadPly((kAssimp / "PLY/cube_binary.ply").string());
  EXPECT_EQ(a.triangleCount(), 12u);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.indices, b.indices);
}

TEST(Ply, TruncatedAndMalformedFilesAreRejected) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  EXPECT_NE(errorOf([&] { parsePly(header + "0 0 0\n1 0 0\n", "t.ply"); }).find("t.ply: truncated"), std::string::npos);
  EXPECT_NE(errorOf([&] { parsePly(header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "t.ply"); }).find("out of range"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { parsePly(header + "0 0 nan\n1 0 0\n0 1 0\n3 0 1 2\n", "t.ply"); }).find("non-finite"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { parsePly("ply\nformat ascii 1.0\n", "t.ply"); }).find("end_header"), std::string::npos);
  EXPECT_NE(errorOf([&] { parsePly("solid x\n", "t.ply"); }).find("not a PLY"), std::string::npos);
  // A binary body cut short.
  std::string bin =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  bin += std::string(20, '\0');
  EXPECT_NE(errorOf([&] { parsePly(bin, "b.ply"); }).find("b.ply: truncated"), std::string::npos);
}

TEST(Gltf, TheEngineModelLoadsWithManyTriangles) {
  REQUIRE_ASSIMP_MODELS();
  const Mesh m = loadGltf((kAssimp / "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb").string());
  EXPECT_GT(m.triangleCount(), 100000u);
  EXPECT_EQ(m.normals.size(), m.positions.size());
}

TEST(Gltf, BrokenFilesOfAssimpTestModelsGetOneClearMessage) {
  REQUIRE_ASSIMP_MODELS();
  struct Case {
    const char* file;
    const char* expect;
  };
  const Case cases[] = {
      {"glTF2/IndexOutOfRange/IndexOutOfRange.gltf", "out of range"},
      {"glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf", "out of range"},
      {"glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "non-finite"},
      {"glTF2/RecursiveNodes/RecursiveNodes.gltf", "cycle"},
      {"glTF2/MissingBin/BoxTextured.gltf", "BoxTextured.gltf: "},
      {"glTF2/SchemaFailures/sceneWrongType.gltf", "sceneWrongType.gltf: "},
      {"glTF2/wrongTypes/badArray.gltf", "badArray.gltf: "},
      {"glTF2/wrongTypes/badNumber.gltf", "badNumber.gltf: "},
      {"glTF2/wrongTypes/badString.gltf", "badString.gltf: "},
      {"glTF2/wrongTypes/badObject.gltf", "badObject.gltf: "},
      {"glTF2/wrongTypes/badUint.gltf", "badUint.gltf: "},
      {"glTF2/draco/2CylinderEngine.gltf", "2CylinderEngine.gltf: "},
  };
  for (const Case& c : cases) {
    const std::string path = (kAssimp / c.file).string();
    if (!fs::exists(path)) continue;
    const std::string msg = errorOf([&] { loadGltf(path); });
    EXPECT_NE(msg, "(no error)") << c.file << " loaded without an error";
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.file << ": " << msg;
    EXPECT_EQ(msg.rfind(path, 0), 0u) << "message does not start with the file: " << msg;
  }
}

TEST(Gltf, TruncatedGlbIsRejected) {
  REQUIRE_ASSIMP_MODELS();
  std::ifstream in(kAssimp / "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  const fs::path cut = tempFile("cut.glb", bytes.substr(0, bytes.size() / 3));
  const std::string msg = errorOf([&] { loadGltf(cut.string()); });
  EXPECT_EQ(msg.rfind(cut.string() + ": ", 0), 0u) << msg;
}

TEST(Image, PngRoundTripAndComparison) {
  ImageRGBA8 a;
  a.width = 8;
  a.height = 4;
  a.pixels.assign(8 * 4 * 4, 0);
  for (size_t i = 0; i < a.pixels.size(); ++i) a.pixels[i] = static_cast<uint8_t>(i * 7);
  const fs::path p = fs::temp_directory_path() / "strata_unit" / "rt.png";
  writePng(p.string(), a);
  const ImageRGBA8 b = readPng(p.string());
  EXPECT_EQ(a.pixels, b.pixels);
  ImageRGBA8 c = a;
  c.at(3, 2)[1] = static_cast<uint8_t>(c.at(3, 2)[1] + 10);
  EXPECT_TRUE(compareImages(a, b, {0, 0.0}).passed);
  const auto r = compareImages(a, c, {2, 0.0});
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.differentPixels, 1u);
  EXPECT_EQ(r.maxChannelDifference, 10);
  EXPECT_TRUE(compareImages(a, c, {10, 0.0}).passed);
  EXPECT_TRUE(compareImages(a, c, {2, 1.0 / 32.0}).passed);
  // A failed golden comparison leaves actual, expected and diff images behind.
  const fs::path prefix = fs::temp_directory_path() / "strata_unit" / "golden_fail";
  fs::remove(prefix.string() + ".diff.png");
  EXPECT_FALSE(compareWithGolden(c, p.string(), prefix.string(), {2, 0.0}).passed);
  EXPECT_TRUE(fs::exists(prefix.string() + ".diff.png"));
  EXPECT_NE(errorOf([&] { readPng("/nonexistent.png"); }).find("/nonexistent.png"), std::string::npos);
}

TEST(BuiltinScenes, CoplanarCopiesShareOneMeshAndTransformWhenExact) {
  const Scene s = builtinScene("coplanar?copies=4&mode=exact&mesh=cube");
  ASSERT_EQ(s.objects.size(), 4u);
  ASSERT_EQ(s.meshes.size(), 1u);
  for (const auto& o : s.objects) {
    EXPECT_EQ(o.mesh, 0u);
    EXPECT_EQ(o.transform, s.objects[0].transform);
  }
  EXPECT_EQ(s.triangleCount(), 4u * 12u);
  // The default: three exact copies of a sphere.
  const Scene d = builtinScene("coplanar");
  EXPECT_EQ(d.objects.size(), 3u);
  EXPECT_EQ(d.meshes.size(), 1u);
}

TEST(BuiltinScenes, ReorderedCopiesAreTheSameSurfaceSpecifiedDifferently) {
  const Scene s = builtinScene("coplanar?copies=6&mode=reordered&mesh=cube");
  ASSERT_EQ(s.objects.size(), 6u);
  ASSERT_EQ(s.meshes.size(), 6u);
  for (uint32_t i = 0; i < 6; ++i) {
    EXPECT_EQ(s.objects[i].mesh, i);
    EXPECT_EQ(s.objects[i].transform, s.objects[0].transform);
    EXPECT_EQ(s.meshes[i].triangleCount(), (i < 3 ? 1u : 4u) * 12u) << i;
  }
  // Copy 1: the same triangles, corners rotated by one (winding kept).
  const Mesh& a = s.meshes[0];
  const Mesh& b = s.meshes[1];
  for (size_t t = 0; t < a.indices.size(); t += 3) {
    EXPECT_EQ(b.indices[t], a.indices[t + 1]);
    EXPECT_EQ(b.indices[t + 1], a.indices[t + 2]);
    EXPECT_EQ(b.indices[t + 2], a.indices[t]);
  }
  // Split copies: every new vertex on the cube's surface (a face plane at |coordinate| = 1).
  for (const glm::vec3& p : s.meshes[3].positions)
    EXPECT_FLOAT_EQ(std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}), 1.0f);
}

TEST(BuiltinScenes, ThreeCubesShareFacePlanesOnOneLattice) {
  const Scene s = builtinScene("threecubes");
  ASSERT_EQ(s.objects.size(), 3u);
  for (const auto& o : s.objects) EXPECT_EQ(o.transform, glm::mat4(1.0f));
  // 6 faces of 4 x 4 cells of 0.5, two triangles each.
  for (const auto& m : s.meshes) EXPECT_EQ(m.triangleCount(), 6u * 16u * 2u);
  // The front face cell [1, 1.5] x [1, 1.5] at z = 2 is the same two triangles in all three.
  auto cellTriangles = [](const Mesh& m) {
    std::vector<std::array<glm::vec3, 3>> out;
    for (size_t t = 0; t < m.indices.size(); t += 3) {
      const std::array<glm::vec3, 3> tri{m.positions[m.indices[t]], m.positions[m.indices[t + 1]],
                                         m.positions[m.indices[t + 2]]};
      bool in = true;
      for (const auto& p : tri) in = in && p.z == 2.0f && p.x >= 1.0f && p.x <= 1.5f && p.y >= 1.0f && p.y <= 1.5f;
      if (in) out.push_back(tri);
    }
    return out;
  };
  const auto a = cellTriangles(s.meshes[0]);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(cellTriangles(s.meshes[1]), a);
  EXPECT_EQ(cellTriangles(s.meshes[2]), a);
}

TEST(BuiltinScenes, SyntheticCoplanarShareDuplicatesTheLeftShareOfEveryQuad) {
  const float aspect = 4.0f / 3.0f;
  // cp = 0 is the scene as it was, bit for bit.
  const Scene plain = makeSyntheticScene(8, 0.5f, aspect, 3);
  const Scene zero = builtinScene("synthetic?n=8&seed=3&cp=0", aspect);
  EXPECT_EQ(zero.meshes[0].positions, plain.meshes[0].positions);
  EXPECT_EQ(zero.meshes[0].indices, plain.meshes[0].indices);
  // cp = 0.25, dup = 3: per quad a right piece and three copies of the left piece.
  const Scene s = builtinScene("synthetic?n=8&seed=3&cp=0.25&dup=3", aspect);
  EXPECT_EQ(s.triangleCount(), 8u * 4u * 2u);
  const Scene all = builtinScene("synthetic?n=8&seed=3&cp=1", aspect);
  EXPECT_EQ(all.triangleCount(), 8u * 2u * 2u);
}

TEST(BuiltinScenes, BadParametersGetOneClearMessage) {
  auto err = [](const std::string& spec) { return errorOf([&] { builtinScene(spec); }); };
  EXPECT_EQ(err("coplanar?copies=0"), "builtin:coplanar?copies=0: copies must be a number in [1, 64], got '0'");
  EXPECT_EQ(err("coplanar?copies=2.5"), "builtin:coplanar?copies=2.5: copies must be an integer in [1, 64]");
  EXPECT_EQ(err("coplanar?mode=fuzzy"), "builtin:coplanar?mode=fuzzy: mode must be exact or reordered");
  EXPECT_EQ(err("coplanar?mesh=teapot"), "builtin:coplanar?mesh=teapot: mesh must be sphere, cube, torus or quad");
  EXPECT_EQ(err("coplanar?size=3"), "builtin:coplanar?size=3: unknown parameter 'size' (copies, mode, mesh)");
  EXPECT_EQ(err("coplanar?copies"), "builtin:coplanar?copies: parameter 'copies' is not key=value");
  EXPECT_EQ(err("coplanar?copies=10&mode=reordered"),
            "builtin:coplanar?copies=10&mode=reordered: mode=reordered makes at most 9 distinct copies (copies in [1, "
            "9])");
  EXPECT_EQ(err("threecubes?n=2"), "builtin:threecubes?n=2: this built-in scene takes no parameters");
  EXPECT_EQ(err("synthetic?cp=1.5"), "builtin:synthetic?cp=1.5: cp must be a number in [0, 1], got '1.5'");
  EXPECT_EQ(err("synthetic?cp=0.5&dup=1"), "builtin:synthetic?cp=0.5&dup=1: dup must be a number in [2, 64], got '1'");
  EXPECT_EQ(err("synthetic?n=0"), "builtin:synthetic?n=0: n must be a number in [1, 65536], got '0'");
}
