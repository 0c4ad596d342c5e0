// Issue 13: scene materials and requests (assets/scenes/README.md "Materials and requests"):
// defaults that reproduce the scenes written before them, every field parsed, glTF alphaMode
// mapped, and every bad value refused naming the file and the JSON path.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "scene/scene.h"

namespace fs = std::filesystem;
using namespace strata;

namespace {

std::string refusal(const std::string& json, const std::string& source = "req.json") {
  try {
    parseScene(json, source, ".");
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("other: ") + e.what();
  }
  return "no error";
}

// A scene of two cubes with `a` and `b` as the extra fields of the two objects and `top`
// as extra scene fields.
std::string twoCubes(const std::string& a, const std::string& b = "", const std::string& top = "") {
  return R"({"meshes": {"box": {"generator": "cube"}}, "objects": [
    {"name": "a", "mesh": "box")" +
         a + R"(},
    {"name": "b", "mesh": "box", "translate": [0.5, 0, 0])" +
         b + R"(}]
    )" + top +
         "}";
}

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

}  // namespace

TEST(SceneRequests, OldScenesKeepTheirMeaning) {
  // No new field: an object with alpha < 1 is transparent, one without alpha opaque, the frame
  // exact with no budget; no effect requested.
  const Scene s = parseScene(twoCubes(R"(, "alpha": 0.5)"), "old.json", ".");
  EXPECT_EQ(materialOf(s.objects[0]), Material::Transparent);
  EXPECT_EQ(materialOf(s.objects[1]), Material::Opaque);
  EXPECT_FALSE(s.objects[0].material.has_value());
  EXPECT_EQ(s.frame.accuracy.kind, AccuracyRequirement::Kind::Exact);
  EXPECT_EQ(s.frame.memoryBudget, 0u);
  for (const auto& o : s.objects) {
    EXPECT_FALSE(o.trim);
    EXPECT_FALSE(o.clipped);
    EXPECT_FALSE(o.checkCoplanarity);
    EXPECT_TRUE(o.collideWith.empty());
  }
  // Every shipped scene file still loads (those whose meshes are installed).
  for (const auto& e : fs::directory_iterator(fs::path(STRATA_SOURCE_DIR) / "assets" / "scenes")) {
    if (e.path().extension() != ".json") continue;
    try {
      loadScene(e.path().string());
    } catch (const InputError& err) {
      const std::string m = err.what();
      // A mesh of a Debian package that is not installed here is not this test's business.
      if (m.find("cannot open") == std::string::npos) ADD_FAILURE() << m;
    }
  }
  // Built-in scenes: alpha decides, as before.
  const Scene d = builtinScene("default");
  for (const auto& o : d.objects) EXPECT_EQ(materialOf(o), Material::Transparent) << o.name;
  const Scene t = builtinScene("threecubes");
  for (const auto& o : t.objects) EXPECT_EQ(materialOf(o), o.color.a < 1 ? Material::Transparent : Material::Opaque);
}

TEST(SceneRequests, FieldsParsed) {
  const Scene s = parseScene(
      twoCubes(R"(, "material": "transparent", "check_coplanarity": true, "collide_with": ["b"])",
               R"(, "material": "opaque")", R"(, "frame": {"accuracy": "k-nearest:8", "memory_budget_mib": 64})"),
      "f.json", ".");
  EXPECT_EQ(materialOf(s.objects[0]), Material::Transparent);  // alpha 1, still transparent: asked
  EXPECT_EQ(materialOf(s.objects[1]), Material::Opaque);
  EXPECT_TRUE(s.objects[0].checkCoplanarity);
  ASSERT_EQ(s.objects[0].collideWith.size(), 1u);
  EXPECT_EQ(s.objects[0].collideWith[0], 1u);
  EXPECT_EQ(s.frame.accuracy.kind, AccuracyRequirement::Kind::KNearest);
  EXPECT_EQ(s.frame.accuracy.k, 8u);
  EXPECT_EQ(s.frame.memoryBudget, 64ull << 20);

  const Scene t = parseScene(twoCubes(R"(, "trim": true, "rule": "border")", R"(, "clip": true)",
                                      R"(, "clip": {"point": [0, 0, 0], "normal": [0, 0, 1], "cap": true},
                                          "frame": {"accuracy": "approximate:4"})"),
                             "t.json", ".");
  EXPECT_TRUE(t.objects[0].trim);
  EXPECT_TRUE(t.objects[1].clipped);
  EXPECT_EQ(t.frame.accuracy.kind, AccuracyRequirement::Kind::Approximate);
  EXPECT_FLOAT_EQ(t.frame.accuracy.maxImageError, 4.0f);
  EXPECT_EQ(t.frame.accuracy.text(), "approximate:4");
}

TEST(SceneRequests, BadValuesNamed) {
  EXPECT_HAS(refusal(twoCubes(R"(, "material": "glass")")),
             "req.json: objects[0].material: unknown material 'glass' (opaque, transparent)");
  EXPECT_HAS(refusal(twoCubes(R"(, "material": 3)")), "req.json: objects[0].material: expected a string");
  EXPECT_HAS(refusal(twoCubes(R"(, "alpha": 0.5, "material": "opaque")")),
             "req.json: objects[0].material: opaque, but alpha is 0.5");
  EXPECT_HAS(refusal(twoCubes(R"(, "trim": "yes")")), "req.json: objects[0].trim: expected true or false");
  EXPECT_HAS(refusal(twoCubes("", R"(, "check_coplanarity": 1)")),
             "req.json: objects[1].check_coplanarity: expected true or false");
  EXPECT_HAS(refusal(twoCubes(R"(, "clip": true)")),
             "req.json: objects[0].clip: the scene has no 'clip' plane to cut it with");
  EXPECT_HAS(refusal(twoCubes(R"(, "collide_with": ["c"])")),
             "req.json: objects[0].collide_with[0]: unknown object 'c'");
  EXPECT_HAS(refusal(twoCubes(R"(, "collide_with": ["a"])")),
             "req.json: objects[0].collide_with[0]: an object cannot collide with itself");
  EXPECT_HAS(refusal(twoCubes(R"(, "collide_with": [])")),
             "req.json: objects[0].collide_with: expected a non-empty array of object names");
  EXPECT_HAS(refusal(twoCubes(R"(, "trim": true)", R"(, "collide_with": ["a"])")),
             "req.json: objects: the scene asks for trim/clip collide_with at once; a frame computes one of trim, "
             "csg, collide");
  EXPECT_HAS(refusal(twoCubes(R"(, "trim": true)", "", R"(, "csg": ["-", "a", "b"])")), "at once");
  // The accuracy requirement and the budget.
  EXPECT_HAS(refusal(twoCubes("", "", R"(, "frame": {"accuracy": "fast"})")),
             "req.json: frame.accuracy: 'fast': unknown accuracy requirement (exact, k-nearest:K with K in 1..1024, "
             "approximate:E with E in (0, 255] levels)");
  EXPECT_HAS(refusal(twoCubes("", "", R"(, "frame": {"accuracy": "k-nearest:0"})")),
             "req.json: frame.accuracy: 'k-nearest:0': K must be an integer in 1..1024");
  EXPECT_HAS(refusal(twoCubes("", "", R"(, "frame": {"accuracy": "k-nearest:2.5"})")), "K must be an integer");
  EXPECT_HAS(refusal(twoCubes("", "", R"(, "frame": {"accuracy": "k-nearest:"})")), "needs a value after ':'");
  EXPECT_HAS(refusal(twoCubes("", "", R"(, "frame": {"accuracy": "approximate:300"})")),
             "req.json: frame.accuracy: 'approximate:300': the max image error must be in (0, 255]");
  EXPECT_HAS(refusal(twoCubes("", "", R"(, "frame": {"accuracy": "approximate:x"})")), "'x' is not a number");
  EXPECT_HAS(refusal(twoCubes("", "", R"(, "frame": {"accuracy": 8})")), "req.json: frame.accuracy: expected a string");
  EXPECT_HAS(refusal(twoCubes("", "", R"(, "frame": {"memory_budget_mib": -1})")),
             "req.json: frame.memory_budget_mib: must be in (0, 1048576] MiB");
  EXPECT_HAS(refusal(twoCubes("", "", R"(, "frame": {"memory_budget_mib": "lots"})")),
             "req.json: frame.memory_budget_mib: expected a number");
  EXPECT_HAS(refusal(twoCubes("", "", R"(, "frame": {"budget": 1})")), "req.json: frame: unknown key 'budget'");
  EXPECT_HAS(refusal(twoCubes("", "", R"(, "frame": [])")), "req.json: frame: expected an object");
  // The command line's spelling goes through the same parser.
  try {
    parseAccuracy("k-nearest:-3", "--accuracy", "value");
    ADD_FAILURE() << "k-nearest:-3 accepted";
  } catch (const InputError& e) {
    EXPECT_HAS(e.what(), "--accuracy: value: 'k-nearest:-3': K must be an integer in 1..1024");
  }
}

namespace {
// A one-triangle glTF with one material of `material` (JSON) on its primitive.
std::string gltfWithMaterial(const std::string& material) {
  const std::string b64 = "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA";
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
    "materials": [)" +
         material + R"(],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)" +
         b64 + R"("}]})";
}
Scene sceneOfGltf(const std::string& material, const std::string& objectExtra = "") {
  const fs::path dir = fs::temp_directory_path() / "strata_scene_requests";
  fs::create_directories(dir);
  std::ofstream(dir / "m.gltf") << gltfWithMaterial(material);
  std::ofstream(dir / "s.json") << R"({"meshes": {"m": {"gltf": "m.gltf"}}, "objects": [{"mesh": "m")" + objectExtra +
                                       "}]}";
  return loadScene((dir / "s.json").string());
}
}  // namespace

TEST(SceneRequests, GltfAlphaModeMapped) {
  const Scene blend =
      sceneOfGltf(R"({"alphaMode": "BLEND", "pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 0.4]}})");
  EXPECT_EQ(materialOf(blend.objects[0]), Material::Transparent);
  EXPECT_FLOAT_EQ(blend.objects[0].color.a, 0.4f);
  const Scene mask = sceneOfGltf(R"({"alphaMode": "MASK", "alphaCutoff": 0.3})");
  EXPECT_EQ(materialOf(mask.objects[0]), Material::Opaque);
  const Scene opaque = sceneOfGltf(R"({"alphaMode": "OPAQUE"})");
  EXPECT_EQ(materialOf(opaque.objects[0]), Material::Opaque);
  // The scene file's own fields win over the glTF's.
  const Scene overridden = sceneOfGltf(R"({"alphaMode": "BLEND"})", R"(, "material": "opaque")");
  EXPECT_EQ(materialOf(overridden.objects[0]), Material::Opaque);
  const Scene alpha = sceneOfGltf(
      R"({"alphaMode": "BLEND", "pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 0.4]}})", R"(, "alpha": 0.9)");
  EXPECT_FLOAT_EQ(alpha.objects[0].color.a, 0.9f);
  try {
    sceneOfGltf(R"({"alphaMode": "GLASS"})");
    ADD_FAILURE() << "alphaMode GLASS accepted";
  } catch (const InputError& e) {
    EXPECT_HAS(e.what(), "m.gltf: material 0 (''): unknown alphaMode 'GLASS' (OPAQUE, MASK, BLEND)");
  }
}
