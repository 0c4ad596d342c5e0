#include "scene/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <sstream>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/finite.h"
#include "scene/generators.h"
#include "scene/gltf.h"
#include "scene/js_mesh.h"
#include "scene/obj.h"
#include "scene/ply.h"

namespace strata {

using json = nlohmann::json;
namespace fs = std::filesystem;

glm::mat4 Camera::view() const { return glm::lookAt(eye, target, up); }

glm::mat4 Camera::projection(float aspect) const {
  glm::mat4 p = glm::perspectiveRH_ZO(glm::radians(fovyDegrees), aspect, nearPlane, farPlane);
  p[1][1] *= -1.0f;  // Vulkan's y points down
  return p;
}

size_t Scene::triangleCount() const {
  size_t n = 0;
  for (const auto& o : objects) n += meshes[o.mesh].triangleCount();
  return n;
}

void Scene::bounds(glm::vec3& lo, glm::vec3& hi) const {
  lo = glm::vec3(std::numeric_limits<float>::max());
  hi = glm::vec3(-std::numeric_limits<float>::max());
  for (const auto& o : objects)
    for (const glm::vec3& p : meshes[o.mesh].positions) {
      const glm::vec3 w = glm::vec3(o.transform * glm::vec4(p, 1.0f));
      lo = glm::min(lo, w);
      hi = glm::max(hi, w);
    }
}

Camera frameBounds(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& dir, float fovyDegrees) {
  Camera c;
  const glm::vec3 centre = 0.5f * (lo + hi);
  const float radius = std::max(0.5f * glm::length(hi - lo), 1e-3f);
  const float dist = radius / std::sin(glm::radians(fovyDegrees) * 0.5f) * 1.05f;
  c.target = centre;
  c.eye = centre + glm::normalize(dir) * dist;
  c.fovyDegrees = fovyDegrees;
  c.nearPlane = std::max(dist - radius * 1.1f, dist * 0.01f);
  c.farPlane = dist + radius * 1.1f;
  c.up = std::abs(glm::normalize(dir).y) > 0.99f ? glm::vec3(0, 0, -1) : glm::vec3(0, 1, 0);
  return c;
}

namespace {

// Typed access to the JSON with errors that name the file and the JSON path.
struct Ctx {
  std::string source;
  std::string baseDir;
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(source, where + ": " + what);
  }
  float number(const json& j, const std::string& where) const {
    if (!j.is_number()) fail(where, "expected a number, got " + std::string(j.type_name()));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(where, "not a finite number");
    // 1e39 is finite as a double but infinite as a float (and the cast undefined).
    if (!fitsFloat(v)) fail(where, "out of the 32-bit float range (|x| > 3.4e38)");
    return static_cast<float>(v);
  }
  uint32_t count(const json& j, const std::string& where, uint32_t lo, uint32_t hi) const {
    if (!j.is_number_integer() && !j.is_number_unsigned())
      fail(where, "expected an integer, got " + std::string(j.type_name()));
    const long long v = j.get<long long>();
    if (v < lo || v > hi) fail(where, "must be in " + std::to_string(lo) + ".." + std::to_string(hi));
    return static_cast<uint32_t>(v);
  }
  template <int N>
  glm::vec<N, float> vec(const json& j, const std::string& where) const {
    if (!j.is_array() || j.size() != N) fail(where, "expected an array of " + std::to_string(N) + " numbers");
    glm::vec<N, float> v;
    for (int i = 0; i < N; ++i) v[i] = number(j[i], where + "[" + std::to_string(i) + "]");
    return v;
  }
  std::string string(const json& j, const std::string& where) const {
    if (!j.is_string()) fail(where, "expected a string, got " + std::string(j.type_name()));
    return j.get<std::string>();
  }
  std::string path(const json& j, const std::string& where) const {
    fs::path p = string(j, where);
    return (p.is_absolute() ? p : fs::path(baseDir) / p).lexically_normal().string();
  }
};

void checkKeys(const Ctx& c, const json& j, const std::string& where, std::initializer_list<const char*> allowed) {
  if (!j.is_object()) c.fail(where, "expected an object, got " + std::string(j.type_name()));
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || it.key() == a;
    if (!ok) c.fail(where, "unknown key '" + it.key() + "'");
  }
}

Mesh meshFrom(const Ctx& c, const json& j, const std::string& where, GltfMaterialSummary* gltfMaterials) {
  checkKeys(c, j, where,
            {"generator", "obj", "ply", "gltf", "js", "n", "coverage", "aspect", "spacing", "count", "size", "seed",
             "slices", "stacks", "major", "minor", "major_segments", "minor_segments"});
  int sources = 0;
  for (const char* k : {"generator", "obj", "ply", "gltf", "js"}) sources += j.contains(k) ? 1 : 0;
  if (sources != 1) c.fail(where, "needs exactly one of 'generator', 'obj', 'ply', 'gltf', 'js'");
  try {
    if (j.contains("obj")) return loadObj(c.path(j["obj"], where + ".obj"));
    if (j.contains("ply")) return loadPly(c.path(j["ply"], where + ".ply"));
    if (j.contains("gltf")) return loadGltf(c.path(j["gltf"], where + ".gltf"), gltfMaterials);
    if (j.contains("js")) return loadJsMesh(c.path(j["js"], where + ".js"));
  } catch (const InputError& e) {
    // Keep the mesh file's own message, and say which scene asked for it.
    throw InputError(e.source(), e.problem() + " (mesh " + where + " of scene " + c.source + ")");
  }
  const std::string g = c.string(j["generator"], where + ".generator");
  auto opt = [&](const char* key, float def) { return j.contains(key) ? c.number(j[key], where + "." + key) : def; };
  auto optN = [&](const char* key, uint32_t def, uint32_t lo, uint32_t hi) {
    return j.contains(key) ? c.count(j[key], where + "." + key, lo, hi) : def;
  };
  if (g == "quad") return makeQuad();
  if (g == "cube") return makeCube();
  if (g == "sphere") return makeSphere(optN("slices", 48, 3, 4096), optN("stacks", 24, 2, 4096));
  if (g == "torus")
    return makeTorus(opt("major", 1.0f), opt("minor", 0.35f), optN("major_segments", 64, 3, 4096),
                     optN("minor_segments", 24, 3, 4096));
  if (g == "parallel_quads") return makeParallelQuads(optN("n", 8, 1, 4096), opt("spacing", 0.1f));
  if (g == "triangle_soup")
    return makeTriangleSoup(optN("count", 1000, 1, 10000000), opt("size", 0.4f), optN("seed", 1, 0, 0xffffffffu));
  c.fail(where + ".generator",
         "unknown generator '" + g + "' (quad, cube, sphere, torus, parallel_quads, triangle_soup)");
}

glm::mat4 transformFrom(const Ctx& c, const json& o, const std::string& where) {
  glm::mat4 m(1.0f);
  if (o.contains("translate")) m = glm::translate(m, c.vec<3>(o["translate"], where + ".translate"));
  if (o.contains("rotate_deg")) {
    const glm::vec3 r = c.vec<3>(o["rotate_deg"], where + ".rotate_deg");
    m = glm::rotate(m, glm::radians(r.z), {0, 0, 1});
    m = glm::rotate(m, glm::radians(r.y), {0, 1, 0});
    m = glm::rotate(m, glm::radians(r.x), {1, 0, 0});
  }
  if (o.contains("scale")) {
    const json& s = o["scale"];
    const glm::vec3 sv = s.is_number() ? glm::vec3(c.number(s, where + ".scale")) : c.vec<3>(s, where + ".scale");
    if (sv.x == 0.0f || sv.y == 0.0f || sv.z == 0.0f)
      c.fail(where + ".scale", "a zero scale makes the object degenerate");
    m = glm::scale(m, sv);
  }
  return m;
}

TrimRule ruleFrom(const Ctx& c, const json& j, const std::string& where) {
  const std::string name = c.string(j, where);
  try {
    return trimRuleFromName(name, c.source);
  } catch (const InputError& e) {
    c.fail(where, e.problem());
  }
}

// "csg": a nested array [op, operand, operand, ...] with op "|" (union), "&" (intersection)
// or "-" (difference: the first minus the others); an operand is an object name, a name of
// "csg_define" (a named sub-expression) or a nested array. Definitions that refer to
// themselves, directly or not, are refused as a cycle.
CsgExpr csgFrom(const Ctx& c, const json& e, const std::string& where, const Scene& s, const json* defs,
                std::vector<std::string>& expanding) {
  CsgExpr x;
  if (e.is_string()) {
    const std::string name = e.get<std::string>();
    for (size_t i = 0; i < s.objects.size(); ++i)
      if (s.objects[i].name == name) {
        x.op = CsgExpr::Op::Object;
        x.object = static_cast<uint32_t>(i);
        return x;
      }
    if (defs && defs->contains(name)) {
      if (std::find(expanding.begin(), expanding.end(), name) != expanding.end()) {
        std::string chain;
        for (const auto& n : expanding) chain += n + " -> ";
        c.fail(where, "cycle in csg_define: " + chain + name);
      }
      expanding.push_back(name);
      x = csgFrom(c, (*defs)[name], "csg_define." + name, s, defs, expanding);
      expanding.pop_back();
      return x;
    }
    c.fail(where, "unknown object '" + name + "' in the CSG expression (no object or csg_define of that name)");
  }
  if (!e.is_array() || e.size() < 3 || !e[0].is_string())
    c.fail(where, "expected [\"|\" or \"&\" or \"-\", operand, operand, ...] or an object name");
  const std::string op = e[0].get<std::string>();
  if (op == "|")
    x.op = CsgExpr::Op::Union;
  else if (op == "&")
    x.op = CsgExpr::Op::Intersection;
  else if (op == "-")
    x.op = CsgExpr::Op::Difference;
  else
    c.fail(where + "[0]", "unknown CSG operator '" + op + "' (| union, & intersection, - difference)");
  if (expanding.size() > kTrimMaxStack) c.fail(where, "the CSG expression is nested too deeply");
  for (size_t i = 1; i < e.size(); ++i)
    x.children.push_back(csgFrom(c, e[i], where + "[" + std::to_string(i) + "]", s, defs, expanding));
  return x;
}

void parseTrimFields(const Ctx& c, const json& j, Scene& s) {
  if (j.contains("rule")) s.rule = ruleFrom(c, j["rule"], "rule");
  if (j.contains("clip")) {
    const json& cj = j["clip"];
    checkKeys(c, cj, "clip", {"point", "normal", "cap"});
    if (!cj.contains("point") || !cj.contains("normal")) c.fail("clip", "needs 'point' and 'normal'");
    ClipPlane p;
    p.point = c.vec<3>(cj["point"], "clip.point");
    p.normal = c.vec<3>(cj["normal"], "clip.normal");
    if (p.normal == glm::vec3(0.0f)) c.fail("clip.normal", "the clip plane's normal is zero");
    if (cj.contains("cap")) {
      if (!cj["cap"].is_boolean()) c.fail("clip.cap", "expected true or false");
      p.cap = cj["cap"].get<bool>();
    }
    s.clip = p;
  }
  const json* defs = nullptr;
  if (j.contains("csg_define")) {
    if (!j["csg_define"].is_object()) c.fail("csg_define", "expected an object (name -> CSG expression)");
    defs = &j["csg_define"];
    for (auto it = defs->begin(); it != defs->end(); ++it)
      for (const auto& o : s.objects)
        if (o.name == it.key()) c.fail("csg_define." + it.key(), "the name is also an object's");
  }
  if (j.contains("csg")) {
    std::vector<std::string> expanding;
    s.csg = csgFrom(c, j["csg"], "csg", s, defs, expanding);
    // Every limit of the compiled program (operands, instructions, depth) checked now.
    trimProgramOf(s, TrimMode::Csg);
  } else if (defs) {
    c.fail("csg_define", "named CSG expressions without a 'csg' expression that uses them");
  }
}

bool flag(const Ctx& c, const json& j, const std::string& where) {
  if (!j.is_boolean()) c.fail(where, "expected true or false");
  return j.get<bool>();
}

// Per-object requests (issue 13): material, trim, clip, check_coplanarity. collide_with
// names other objects, so it is resolved in parseFrameRequests once every object is known.
void parseObjectRequests(const Ctx& c, const json& o, const std::string& where, const GltfMaterialSummary& gltf,
                         SceneObject& obj) {
  if (o.contains("material")) {
    const std::string m = c.string(o["material"], where + ".material");
    if (m == "opaque")
      obj.material = Material::Opaque;
    else if (m == "transparent")
      obj.material = Material::Transparent;
    else
      c.fail(where + ".material", "unknown material '" + m + "' (opaque, transparent)");
    if (obj.material == Material::Opaque && obj.color.a < 1.0f) {
      char a[32];
      std::snprintf(a, sizeof a, "%g", double(obj.color.a));
      c.fail(where + ".material",
             std::string("opaque, but alpha is ") + a + " (an opaque object has alpha 1; use \"transparent\")");
    }
  } else if (!o.contains("alpha")) {
    // glTF alphaMode (2.0, 3.9.4) when the scene says nothing: BLEND is transparent with the
    // material's alpha, MASK and OPAQUE are opaque.
    if (gltf.mode == GltfMaterialSummary::Mode::Blend) {
      obj.material = Material::Transparent;
      obj.color.a = gltf.blendAlpha;
    } else if (gltf.mode == GltfMaterialSummary::Mode::Mask) {
      obj.material = Material::Opaque;
    }
  }
  if (o.contains("trim")) obj.trim = flag(c, o["trim"], where + ".trim");
  if (o.contains("clip")) obj.clipped = flag(c, o["clip"], where + ".clip");
  if (o.contains("check_coplanarity"))
    obj.checkCoplanarity = flag(c, o["check_coplanarity"], where + ".check_coplanarity");
}

void parseFrameRequests(const Ctx& c, const json& j, Scene& s) {
  const json& objs = j["objects"];
  for (size_t i = 0; i < objs.size(); ++i) {
    const std::string where = "objects[" + std::to_string(i) + "]";
    if (s.objects[i].clipped && !s.clip) c.fail(where + ".clip", "the scene has no 'clip' plane to cut it with");
    if (!objs[i].contains("collide_with")) continue;
    const json& cw = objs[i]["collide_with"];
    if (!cw.is_array() || cw.empty()) c.fail(where + ".collide_with", "expected a non-empty array of object names");
    for (size_t k = 0; k < cw.size(); ++k) {
      const std::string at = where + ".collide_with[" + std::to_string(k) + "]";
      const std::string name = c.string(cw[k], at);
      uint32_t found = UINT32_MAX;
      for (size_t o = 0; o < s.objects.size(); ++o)
        if (s.objects[o].name == name) found = static_cast<uint32_t>(o);
      if (found == UINT32_MAX) c.fail(at, "unknown object '" + name + "'");
      if (found == i) c.fail(at, "an object cannot collide with itself");
      auto& list = s.objects[i].collideWith;
      if (std::find(list.begin(), list.end(), found) == list.end()) list.push_back(found);
    }
  }
  // One effect program per frame: trim (objects with "trim" or "clip"), csg, or collide.
  bool trim = false, collide = false;
  for (const auto& o : s.objects) {
    trim = trim || o.trim || o.clipped;
    collide = collide || !o.collideWith.empty();
  }
  if (int(trim) + int(s.csg.has_value()) + int(collide) > 1)
    c.fail("objects", std::string("the scene asks for ") + (trim ? "trim/clip " : "") + (s.csg ? "csg " : "") +
                          (collide ? "collide_with " : "") + "at once; a frame computes one of trim, csg, collide");
  if (j.contains("frame")) {
    const json& f = j["frame"];
    checkKeys(c, f, "frame", {"accuracy", "memory_budget_mib"});
    if (f.contains("accuracy"))
      s.frame.accuracy = parseAccuracy(c.string(f["accuracy"], "frame.accuracy"), c.source, "frame.accuracy");
    if (f.contains("memory_budget_mib")) {
      const float mib = c.number(f["memory_budget_mib"], "frame.memory_budget_mib");
      if (!(mib > 0.0f && mib <= 1048576.0f)) c.fail("frame.memory_budget_mib", "must be in (0, 1048576] MiB");
      s.frame.memoryBudget = static_cast<uint64_t>(double(mib) * 1048576.0);
    }
  }
}

}  // namespace

const char* materialName(Material m) { return m == Material::Opaque ? "opaque" : "transparent"; }

Material materialOf(const SceneObject& o) {
  if (o.material) return *o.material;
  return o.color.a < 1.0f ? Material::Transparent : Material::Opaque;
}

std::string AccuracyRequirement::text() const {
  switch (kind) {
    case Kind::Exact:
      return "exact";
    case Kind::KNearest:
      return "k-nearest:" + std::to_string(k);
    case Kind::Approximate: {
      char b[32];
      std::snprintf(b, sizeof b, "approximate:%g", double(maxImageError));
      return b;
    }
  }
  return "?";
}

AccuracyRequirement parseAccuracy(const std::string& text, const std::string& source, const std::string& where) {
  const auto fail = [&](const std::string& what) -> AccuracyRequirement {
    throw InputError(source, where + ": '" + text + "': " + what +
                                 " (exact, k-nearest:K with K in 1..1024, approximate:E with E in (0, 255] levels)");
  };
  AccuracyRequirement r;
  if (text == "exact") return r;
  const size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  if (colon == std::string::npos || colon + 1 == text.size()) {
    if (kind == "k-nearest" || kind == "approximate") return fail("needs a value after ':'");
    return fail("unknown accuracy requirement");
  }
  const std::string v = text.substr(colon + 1);
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end || !std::isfinite(x)) return fail("'" + v + "' is not a number");
  if (kind == "k-nearest") {
    if (x != std::floor(x) || x < 1 || x > 1024) return fail("K must be an integer in 1..1024");
    r.kind = AccuracyRequirement::Kind::KNearest;
    r.k = static_cast<uint32_t>(x);
  } else if (kind == "approximate") {
    if (!(x > 0 && x <= 255)) return fail("the max image error must be in (0, 255]");
    r.kind = AccuracyRequirement::Kind::Approximate;
    r.maxImageError = static_cast<float>(x);
  } else {
    return fail("unknown accuracy requirement");
  }
  return r;
}

Scene parseScene(const std::string& text, const std::string& source, const std::string& baseDir) {
  Ctx c{source, baseDir};
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number that overflows a double (1e1111110: a
    // fuzz_scene finding, tests/fuzz/regressions/scene/).
    throw InputError(source, std::string("malformed JSON: ") + e.what());
  }
  checkKeys(c, j, "scene",
            {"name", "camera", "background", "meshes", "objects", "description", "rule", "clip", "csg", "csg_define",
             "frame"});
  Scene s;
  s.source = source;
  s.name = j.contains("name") ? c.string(j["name"], "name") : fs::path(source).stem().string();
  if (j.contains("background")) s.background = c.vec<4>(j["background"], "background");

  if (!j.contains("meshes") || !j["meshes"].is_object() || j["meshes"].empty())
    c.fail("meshes", "a scene needs a non-empty object 'meshes' (name -> mesh source)");
  std::vector<std::string> names;
  std::vector<GltfMaterialSummary> meshMaterials;
  for (auto it = j["meshes"].begin(); it != j["meshes"].end(); ++it) {
    meshMaterials.emplace_back();
    Mesh m = meshFrom(c, it.value(), "meshes." + it.key(), &meshMaterials.back());
    m.name = it.key();
    if (m.normals.empty()) computeNormals(m);
    validateMesh(m, source);
    s.meshes.push_back(std::move(m));
    names.push_back(it.key());
  }
  if (!j.contains("objects") || !j["objects"].is_array() || j["objects"].empty())
    c.fail("objects", "a scene needs a non-empty array 'objects'");
  for (size_t i = 0; i < j["objects"].size(); ++i) {
    const json& o = j["objects"][i];
    const std::string where = "objects[" + std::to_string(i) + "]";
    checkKeys(c, o, where,
              {"name", "mesh", "translate", "rotate_deg", "scale", "color", "alpha", "flip", "rule", "material", "trim",
               "clip", "check_coplanarity", "collide_with"});
    SceneObject obj;
    const std::string mesh = c.string(o.value("mesh", json()), where + ".mesh");
    auto it = std::find(names.begin(), names.end(), mesh);
    if (it == names.end()) c.fail(where + ".mesh", "no mesh named '" + mesh + "' in 'meshes'");
    obj.mesh = static_cast<uint32_t>(it - names.begin());
    obj.name = o.contains("name") ? c.string(o["name"], where + ".name") : mesh + "#" + std::to_string(i);
    obj.transform = transformFrom(c, o, where);
    {
      // Each number may be a float while the product is not: check the matrix, then where it
      // takes the mesh (an infinite vertex renders nothing and says nothing).
      bool finite = true;
      for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 4; ++row) finite = finite && std::isfinite(obj.transform[col][row]);
      if (!finite) c.fail(where, "the transform (translate, rotate_deg, scale) is not finite as 32-bit floats");
      const Mesh& m = s.meshes[obj.mesh];
      for (std::size_t v = 0; v < m.positions.size(); ++v) {
        const glm::vec4 w = obj.transform * glm::vec4(m.positions[v], 1.0f);
        if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z))
          c.fail(where, "the transform takes vertex " + std::to_string(v) + " of mesh '" + mesh +
                            "' out of the 32-bit float range");
      }
    }
    if (o.contains("color")) obj.color = glm::vec4(c.vec<3>(o["color"], where + ".color"), 1.0f);
    if (o.contains("alpha")) {
      obj.color.a = c.number(o["alpha"], where + ".alpha");
      if (obj.color.a < 0.0f || obj.color.a > 1.0f) c.fail(where + ".alpha", "must be in [0, 1]");
    }
    if (o.contains("rule")) obj.rule = ruleFrom(c, o["rule"], where + ".rule");
    parseObjectRequests(c, o, where, meshMaterials[obj.mesh], obj);
    s.objects.push_back(obj);
    if (o.contains("flip")) {
      if (!o["flip"].is_boolean()) c.fail(where + ".flip", "expected true or false");
      if (o["flip"].get<bool>()) flipObject(s, static_cast<uint32_t>(s.objects.size() - 1));
    }
  }
  parseTrimFields(c, j, s);
  parseFrameRequests(c, j, s);

  glm::vec3 lo, hi;
  s.bounds(lo, hi);
  if (!j.contains("camera") || (j["camera"].is_string() && j["camera"] == "auto")) {
    s.camera = frameBounds(lo, hi, {0.6f, 0.5f, 1.0f}, 45.0f);
    const Camera& a = s.camera;
    if (!std::isfinite(a.nearPlane) || !std::isfinite(a.farPlane) || !std::isfinite(a.eye.x) ||
        !std::isfinite(a.eye.y) || !std::isfinite(a.eye.z) || !(a.farPlane > a.nearPlane))
      c.fail("camera", "the scene is too large to frame automatically in 32-bit floats; give a camera");
  } else {
    const json& cj = j["camera"];
    checkKeys(c, cj, "camera", {"eye", "target", "up", "fovy_deg", "near", "far"});
    s.camera.eye = c.vec<3>(cj.value("eye", json()), "camera.eye");
    if (cj.contains("target")) s.camera.target = c.vec<3>(cj["target"], "camera.target");
    if (cj.contains("up")) s.camera.up = c.vec<3>(cj["up"], "camera.up");
    if (cj.contains("fovy_deg")) s.camera.fovyDegrees = c.number(cj["fovy_deg"], "camera.fovy_deg");
    if (cj.contains("near")) s.camera.nearPlane = c.number(cj["near"], "camera.near");
    if (cj.contains("far")) s.camera.farPlane = c.number(cj["far"], "camera.far");
    if (!(s.camera.fovyDegrees > 1.0f && s.camera.fovyDegrees < 179.0f))
      c.fail("camera.fovy_deg", "must be in (1, 179)");
    if (!(s.camera.nearPlane > 0.0f && s.camera.farPlane > s.camera.nearPlane))
      c.fail("camera", "needs 0 < near < far");
    if (glm::length(s.camera.eye - s.camera.target) == 0.0f) c.fail("camera", "eye and target coincide");
    const glm::mat4 vp = s.camera.projection(1.0f) * s.camera.view();
    bool finite = true;
    for (int col = 0; col < 4; ++col)
      for (int row = 0; row < 4; ++row) finite = finite && std::isfinite(vp[col][row]);
    if (!finite) c.fail("camera", "the view or projection matrix is not finite in 32-bit floats (values too large)");
  }
  return s;
}

Scene loadScene(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "cannot open scene file");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parseScene(ss.str(), path, fs::path(path).parent_path().string());
}

namespace {

// The built-in scenes, in the same JSON the files use, so both paths share one parser.
const char* kDefaultScene = R"json({
  "name": "default",
  "description": "overlapping translucent solids in front of 8 parallel quads: a few depth layers everywhere",
  "background": [0.08, 0.08, 0.1, 1.0],
  "meshes": {
    "sphere": {"generator": "sphere", "slices": 64, "stacks": 32},
    "torus": {"generator": "torus", "major": 1.0, "minor": 0.35},
    "cube": {"generator": "cube"},
    "layers": {"generator": "parallel_quads", "n": 8, "spacing": 0.15}
  },
  "objects": [
    {"name": "sphere", "mesh": "sphere", "translate": [-0.9, 0.2, 0.4], "scale": 0.9, "color": [0.9, 0.3, 0.2], "alpha": 0.5},
    {"name": "torus", "mesh": "torus", "translate": [0.8, 0.1, 0.5], "rotate_deg": [70, 10, 0], "color": [0.2, 0.7, 0.3], "alpha": 0.6},
    {"name": "cube", "mesh": "cube", "translate": [0.1, -0.2, -0.3], "rotate_deg": [25, 35, 0], "scale": 0.7, "color": [0.25, 0.45, 0.9], "alpha": 0.4},
    {"name": "layers", "mesh": "layers", "translate": [0, 0, -1.2], "scale": [2.2, 1.6, 1.0], "color": [0.85, 0.85, 0.8], "alpha": 0.25}
  ],
  "camera": {"eye": [0.0, 0.8, 6.0], "target": [0.0, 0.0, -0.3], "fovy_deg": 45, "near": 1.0, "far": 20.0}
})json";

const char* kQuadsScene = R"json({
  "name": "quads",
  "description": "n = 16 parallel quads filling the centre of the frame: exactly 16 fragments per covered pixel",
  "meshes": {"layers": {"generator": "parallel_quads", "n": 16, "spacing": 0.1}},
  "objects": [{"name": "layers", "mesh": "layers", "color": [0.9, 0.8, 0.3], "alpha": 0.2}],
  "camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "fovy_deg": 45, "near": 0.5, "far": 10}
})json";

const char* kCubesScene = R"json({
  "name": "cubes",
  "description": "three partially overlapping cubes (thesis Fig. 6.8 layout)",
  "meshes": {"cube": {"generator": "cube"}},
  "objects": [
    {"name": "a", "mesh": "cube", "translate": [-0.5, 0, 0], "color": [0.9, 0.2, 0.2], "alpha": 0.5},
    {"name": "b", "mesh": "cube", "translate": [0.5, 0, 0], "color": [0.2, 0.9, 0.2], "alpha": 0.5},
    {"name": "c", "mesh": "cube", "translate": [0, 0.5, -0.5], "color": [0.2, 0.2, 0.9], "alpha": 0.5}
  ],
  "camera": {"eye": [2.5, 2.0, 5.0], "target": [0, 0.2, 0], "fovy_deg": 45, "near": 1.0, "far": 20}
})json";

}  // namespace

std::vector<std::string> builtinSceneNames() {
  return {"default",    "quads",     "cubes",   "synthetic", "peelstack", "coplanar",
          "threecubes", "selfcross", "csgpair", "cubeminus", "thinplate", "nurbs"};
}

Scene makeSyntheticScene(uint32_t n, float pd, float aspect, uint64_t seed, Arrival arrival, uint32_t tessellation,
                         float coplanarShare, uint32_t coplanarCopies) {
  Scene s;
  s.name = "synthetic";
  s.source = "<built-in:synthetic?n=" + std::to_string(n) + "&pd=" + std::to_string(pd) +
             (coplanarShare > 0.0f ? "&cp=" + std::to_string(coplanarShare) : "") + ">";
  s.camera.eye = {0, 0, 0};
  s.camera.target = {0, 0, -1};
  s.camera.fovyDegrees = 45.0f;
  s.camera.nearPlane = 1.0f;
  s.camera.farPlane = 20.0f;
  Mesh m;
  m.name = "synthetic";
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> depth(2.0f, 18.0f);
  // Every quad spans the same normalized-device rectangle [-e, e]^2 with e^2 = pd.
  const float e = std::sqrt(pd);
  const float t = std::tan(glm::radians(s.camera.fovyDegrees) * 0.5f);
  std::vector<float> depths(n);
  for (float& d : depths) d = depth(rng);  // drawn in this (random) order
  if (arrival == Arrival::FrontToBack) std::sort(depths.begin(), depths.end());
  if (arrival == Arrival::BackToFront) std::sort(depths.begin(), depths.end(), std::greater<>());
  const uint32_t L = std::max(tessellation, 1u);
  // A piece of quad `depth`: the columns [u0, u1] of the rectangle (0..1 across it).
  struct Piece {
    float depth, u0, u1;
  };
  std::vector<Piece> pieces;
  const float cp = std::clamp(coplanarShare, 0.0f, 1.0f);
  for (float d : depths) {
    if (cp <= 0.0f) {
      pieces.push_back({d, 0.0f, 1.0f});
      continue;
    }
    // The left share cp of every quad is drawn coplanarCopies times from the same vertices
    // (bit-identical depths); the rest once. The split column is computed once per quad,
    // so both pieces share their edge exactly and every pixel is covered once per copy.
    if (cp < 1.0f) pieces.push_back({d, cp, 1.0f});
    for (uint32_t c = 0; c < std::max(coplanarCopies, 1u); ++c) pieces.push_back({d, 0.0f, cp});
  }
  // Duplicates arrive in random order too (sorted arrivals keep a quad's pieces together).
  if (cp > 0.0f && arrival == Arrival::Random) std::shuffle(pieces.begin(), pieces.end(), rng);
  for (const Piece& pc : pieces) {
    const float d = pc.depth;
    const float hy = e * d * t, hx = hy * aspect;
    const float x0 = -hx + 2.0f * hx * pc.u0, x1 = -hx + 2.0f * hx * pc.u1;
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    for (uint32_t j = 0; j <= L; ++j)
      for (uint32_t i = 0; i <= L; ++i) {
        const float u = static_cast<float>(i) / static_cast<float>(L),
                    v = static_cast<float>(j) / static_cast<float>(L);
        const float x = i == 0 ? x0 : i == L ? x1 : x0 + (x1 - x0) * u;
        m.positions.emplace_back(x, -hy + 2.0f * hy * v, -d);
        m.normals.emplace_back(0, 0, 1);
      }
    for (uint32_t j = 0; j < L; ++j)
      for (uint32_t i = 0; i < L; ++i) {
        const uint32_t a = base + j * (L + 1) + i, b = a + 1, c = a + L + 1, dd = c + 1;
        m.indices.insert(m.indices.end(), {a, b, dd, a, dd, c});
      }
  }
  s.meshes.push_back(std::move(m));
  s.objects.push_back(SceneObject{"synthetic", 0, glm::mat4(1.0f), {0.9f, 0.7f, 0.3f, 0.1f}});
  return s;
}

Scene makeCoplanarScene(uint32_t copies, bool exact, const std::string& meshName) {
  Mesh base;
  if (meshName == "sphere")
    base = makeSphere(32, 16);
  else if (meshName == "cube")
    base = makeCube();
  else if (meshName == "torus")
    base = makeTorus(1.0f, 0.35f, 48, 16);
  else if (meshName == "quad")
    base = makeQuad();
  else
    throw InputError("builtin:coplanar", "unknown mesh '" + meshName + "' (sphere, cube, torus, quad)");
  Scene s;
  s.name = "coplanar";
  s.source = "<built-in:coplanar?copies=" + std::to_string(copies) + "&mode=" + (exact ? "exact" : "reordered") +
             "&mesh=" + meshName + ">";
  const glm::mat4 transform = glm::rotate(glm::mat4(1.0f), glm::radians(20.0f), glm::vec3(1, 0, 0));
  for (uint32_t i = 0; i < copies; ++i) {
    if (exact && i == 0) {
      base.name = meshName;
      s.meshes.push_back(base);
    } else if (!exact) {
      // Copy i: corners rotated by i mod 3, split i / 3 times at edge midpoints.
      Mesh m = withRotatedCorners(base, i % 3);
      for (uint32_t k = 0; k < i / 3; ++k) m = withMidpointSplit(m);
      m.name = meshName + "#" + std::to_string(i);
      s.meshes.push_back(std::move(m));
    }
    // Hues around the wheel, half transparent, so the OIT image shows the z-fighting.
    const float h = static_cast<float>(i) / static_cast<float>(copies);
    const glm::vec3 rgb = glm::clamp(glm::abs(glm::mod(h * 6.0f + glm::vec3(0, 4, 2), 6.0f) - 3.0f) - 1.0f, 0.0f, 1.0f);
    s.objects.push_back(
        SceneObject{meshName + "#" + std::to_string(i), exact ? 0u : i, transform, glm::vec4(0.2f + 0.7f * rgb, 0.5f)});
  }
  glm::vec3 lo, hi;
  s.bounds(lo, hi);
  s.camera = frameBounds(lo, hi, {0.3f, 0.4f, 1.0f}, 45.0f);
  return s;
}

Scene makeThreeCubesScene() {
  // Three 2 x 2 x 2 boxes on one lattice of 0.5 cells, all with the identity transform:
  // a = [0,2]^3, b = a shifted by 1 in x, c = a shifted by (0.5, 1, 0). All three share the
  // front (z = 2) and back (z = 0) planes; a and b also share the top (y = 2) and bottom
  // (y = 0); where their faces overlap the triangles are identical, so the depths are too.
  Scene s;
  s.name = "threecubes";
  s.source = "<built-in:threecubes>";
  const glm::vec3 boxes[3] = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}};
  const glm::vec4 colors[3] = {{0.9f, 0.2f, 0.2f, 0.5f}, {0.2f, 0.9f, 0.2f, 0.5f}, {0.2f, 0.2f, 0.9f, 0.5f}};
  const char* names[3] = {"a", "b", "c"};
  for (int i = 0; i < 3; ++i) {
    Mesh m = makeLatticeBox(boxes[i], boxes[i] + glm::vec3(2.0f), 0.5f);
    m.name = names[i];
    s.meshes.push_back(std::move(m));
    s.objects.push_back(SceneObject{names[i], static_cast<uint32_t>(i), glm::mat4(1.0f), colors[i]});
  }
  s.camera.eye = {4.2f, 3.6f, 7.0f};
  s.camera.target = {1.5f, 1.4f, 1.0f};
  s.camera.fovyDegrees = 45.0f;
  s.camera.nearPlane = 2.0f;
  s.camera.farPlane = 20.0f;
  return s;
}

// Trimming, CSG and clipping scenes (thesis ch. 8; assets/scenes/README.md "Trimming").
namespace {
Scene trimSceneBase(const std::string& name) {
  Scene s;
  s.name = name;
  s.source = "<built-in:" + name + ">";
  return s;
}
uint32_t addMeshObject(Scene& s, Mesh m, const std::string& name, const glm::mat4& t, const glm::vec4& color) {
  m.name = name;
  s.meshes.push_back(std::move(m));
  s.objects.push_back(SceneObject{name, static_cast<uint32_t>(s.meshes.size() - 1), t, color});
  return static_cast<uint32_t>(s.objects.size() - 1);
}
CsgExpr csgLeaf(uint32_t o) { return CsgExpr{CsgExpr::Op::Object, o, {}}; }
}  // namespace

Scene makeSelfCrossingScene() {
  Scene s = trimSceneBase("selfcross");
  addMeshObject(s, makePushedSphere(96, 96), "pushed", glm::mat4(1.0f), {0.85f, 0.55f, 0.3f, 0.5f});
  s.rule = TrimRule::Border;
  s.camera.eye = {1.3f, -2.4f, 2.6f};  // from below: the hole the crossing loop opens shows
  s.camera.target = {0.0f, -0.35f, 0.0f};
  s.camera.nearPlane = 1.0f;
  s.camera.farPlane = 10.0f;
  return s;
}

Scene makeCsgPairScene() {
  // Fig. 8.15: two deformed spheres, the first self-crossing (classified by the alternating
  // border), minus the second (a wobbly ball, parity).
  Scene s = trimSceneBase("csgpair");
  const uint32_t a = addMeshObject(s, makePushedSphere(96, 96), "a", glm::translate(glm::mat4(1.0f), {-0.35f, 0, 0}),
                                   {0.9f, 0.45f, 0.25f, 0.5f});
  Mesh wob = makeDeformedSphere(96, 64, [](const glm::vec3& p) {
    const float k = 1.0f + 0.18f * std::sin(4.0f * std::atan2(p.z, p.x)) * std::sin(3.0f * std::acos(p.y));
    return p * k;
  });
  const uint32_t b = addMeshObject(s, std::move(wob), "b",
                                   glm::scale(glm::translate(glm::mat4(1.0f), {0.55f, 0.25f, 0.45f}), glm::vec3(0.75f)),
                                   {0.3f, 0.55f, 0.9f, 0.5f});
  s.objects[a].rule = TrimRule::Border;
  s.objects[b].rule = TrimRule::Parity;
  s.csg = CsgExpr{CsgExpr::Op::Difference, 0, {csgLeaf(a), csgLeaf(b)}};
  s.camera.eye = {1.6f, 1.4f, 3.6f};
  s.camera.target = {0.0f, -0.2f, 0.0f};
  s.camera.nearPlane = 1.0f;
  s.camera.farPlane = 10.0f;
  return s;
}

Scene makeCubeMinusSphereScene() {
  Scene s = trimSceneBase("cubeminus");
  const uint32_t c = addMeshObject(s, makeCube(), "cube", glm::mat4(1.0f), {0.3f, 0.6f, 0.9f, 0.5f});
  const uint32_t b = addMeshObject(s, makeDeformedSphere(96, 64, [](const glm::vec3& p) { return p; }), "ball",
                                   glm::scale(glm::translate(glm::mat4(1.0f), {0.6f, 0.6f, 0.6f}), glm::vec3(0.9f)),
                                   {0.9f, 0.4f, 0.3f, 0.5f});
  s.csg = CsgExpr{CsgExpr::Op::Difference, 0, {csgLeaf(c), csgLeaf(b)}};
  s.clip = ClipPlane{{0.0f, 0.0f, 0.35f}, {0.3f, 0.0f, 1.0f}, true};
  s.camera.eye = {2.6f, 2.2f, 4.2f};
  s.camera.target = {0.0f, 0.0f, 0.0f};
  s.camera.nearPlane = 1.0f;
  s.camera.farPlane = 12.0f;
  return s;
}

Scene makeThinPlateScene() {
  // A box 0.004 thick: its two large faces are coplanar-close (a few depth ULP apart at
  // grazing angles), in front of a ball.
  Scene s = trimSceneBase("thinplate");
  addMeshObject(s, makeCube(), "plate",
                glm::rotate(glm::scale(glm::mat4(1.0f), {1.2f, 1.0f, 0.002f}), 0.0f, glm::vec3(0, 1, 0)),
                {0.8f, 0.8f, 0.3f, 0.5f});
  addMeshObject(s, makeDeformedSphere(64, 48, [](const glm::vec3& p) { return p; }), "ball",
                glm::scale(glm::translate(glm::mat4(1.0f), {0.3f, 0.1f, -0.6f}), glm::vec3(0.55f)),
                {0.3f, 0.8f, 0.5f, 0.5f});
  s.camera.eye = {2.8f, 0.9f, 2.2f};
  s.camera.target = {0.0f, 0.0f, -0.2f};
  s.camera.nearPlane = 0.8f;
  s.camera.farPlane = 10.0f;
  return s;
}

Scene makeNurbsScene(uint32_t level) {
  Scene s = trimSceneBase("nurbs");
  s.source = "<built-in:nurbs?level=" + std::to_string(level) + ">";
  addMeshObject(s, makeBSplineTorus(level), "bspline", glm::mat4(1.0f), {0.6f, 0.75f, 0.35f, 0.5f});
  s.rule = TrimRule::Border;
  s.camera.eye = {1.2f, 3.2f, 3.0f};
  s.camera.target = {0.0f, 0.0f, 0.0f};
  s.camera.nearPlane = 1.0f;
  s.camera.farPlane = 12.0f;
  return s;
}

namespace {
// "name?key=value&key=value" -> name and a lookup that reports unknown keys.
struct BuiltinSpec {
  std::string name;
  std::vector<std::pair<std::string, std::string>> args;
};
BuiltinSpec parseSpec(const std::string& spec) {
  BuiltinSpec b;
  const size_t q = spec.find('?');
  b.name = spec.substr(0, q);
  if (q == std::string::npos) return b;
  std::stringstream ss(spec.substr(q + 1));
  for (std::string kv; std::getline(ss, kv, '&');) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos) throw InputError("builtin:" + spec, "parameter '" + kv + "' is not key=value");
    b.args.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
  }
  return b;
}
double specNumber(const std::string& spec, const std::string& key, const std::string& v, double lo, double hi) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || !(x >= lo && x <= hi)) {
    std::ostringstream range;
    range.precision(10);
    range << key << " must be a number in [" << lo << ", " << hi << "], got '" << v << "'";
    throw InputError("builtin:" + spec, range.str());
  }
  return x;
}
}  // namespace

Scene makePeelStackScene(uint32_t front, uint32_t layers, uint32_t slices, float aspect) {
  // Geometry culling (thesis 6.4, Fig. 6.6): `front` finely tessellated spheres (two layers
  // each) in front of `layers` parallel quads that cover the whole view. Once a sphere and
  // the first quad behind it are peeled, the sphere is peeled completely: the culling skips
  // its triangles for every remaining iteration.
  Scene s;
  s.name = "peelstack";
  s.source = "<built-in:peelstack?front=" + std::to_string(front) + "&layers=" + std::to_string(layers) +
             "&slices=" + std::to_string(slices) + ">";
  s.camera.eye = {0, 0, 6};
  s.camera.target = {0, 0, 0};
  s.camera.nearPlane = 1.0f;
  s.camera.farPlane = 20.0f;
  s.meshes.push_back(makeQuad());
  s.meshes.push_back(makeSphere(slices, slices / 2 + 1));
  s.meshes[0].name = "quad";
  s.meshes[1].name = "sphere";
  // Quads 1.5 .. 3.75 units behind the origin, wide enough to fill the view at that depth.
  const float halfH = std::tan(glm::radians(s.camera.fovyDegrees) * 0.5f) * 12.0f;
  for (uint32_t i = 0; i < layers; ++i) {
    const float z = -1.5f - 2.25f * static_cast<float>(i) / static_cast<float>(std::max(layers - 1, 1u));
    glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, z));
    m = glm::scale(m, glm::vec3(halfH * aspect, halfH, 1.0f));
    const float t = static_cast<float>(i) / static_cast<float>(std::max(layers, 1u));
    s.objects.push_back(SceneObject{"quad" + std::to_string(i), 0, m, {0.3f + 0.6f * t, 0.5f, 0.9f - 0.6f * t, 0.25f}});
  }
  const float xs[4] = {-1.3f, 1.3f, -1.3f, 1.3f}, ys[4] = {0.9f, 0.9f, -0.9f, -0.9f};
  for (uint32_t i = 0; i < front; ++i) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(xs[i], ys[i], 1.0f));
    m = glm::scale(m, glm::vec3(0.8f));
    s.objects.push_back(SceneObject{"sphere" + std::to_string(i), 1, m, {0.9f, 0.6f, 0.2f, 0.4f}});
  }
  return s;
}

Scene builtinScene(const std::string& spec, float aspect) {
  const BuiltinSpec b = parseSpec(spec);
  if (b.name == "synthetic") {
    uint32_t n = 32;
    float pd = 0.5f;
    uint64_t seed = 1;
    Arrival arrival = Arrival::Random;
    uint32_t tess = 1;
    float cp = 0.0f;
    uint32_t dup = 2;
    for (const auto& [k, v] : b.args) {
      if (k == "n")
        n = static_cast<uint32_t>(specNumber(spec, k, v, 1, 65536));
      else if (k == "pd")
        pd = static_cast<float>(specNumber(spec, k, v, 0.0001, 1.0));
      else if (k == "seed")
        seed = static_cast<uint64_t>(specNumber(spec, k, v, 0, 4294967295.0));
      else if (k == "order") {
        if (v == "random")
          arrival = Arrival::Random;
        else if (v == "sorted")
          arrival = Arrival::FrontToBack;
        else if (v == "reverse")
          arrival = Arrival::BackToFront;
        else
          throw InputError("builtin:" + spec, "order must be random, sorted or reverse");
      } else if (k == "tess") {
        tess = static_cast<uint32_t>(specNumber(spec, k, v, 1, 256));
      } else if (k == "cp") {
        cp = static_cast<float>(specNumber(spec, k, v, 0.0, 1.0));
      } else if (k == "dup") {
        const double x = specNumber(spec, k, v, 2, 64);
        if (x != std::floor(x)) throw InputError("builtin:" + spec, "dup must be an integer in [2, 64]");
        dup = static_cast<uint32_t>(x);
      } else
        throw InputError("builtin:" + spec, "unknown parameter '" + k + "' (n, pd, seed, order, tess, cp, dup)");
    }
    return makeSyntheticScene(n, pd, aspect, seed, arrival, tess, cp, dup);
  }
  if (b.name == "coplanar") {
    uint32_t copies = 3;
    std::string mode = "exact", mesh = "sphere";
    for (const auto& [k, v] : b.args) {
      if (k == "copies") {
        const double c = specNumber(spec, k, v, 1, 64);
        if (c != std::floor(c)) throw InputError("builtin:" + spec, "copies must be an integer in [1, 64]");
        copies = static_cast<uint32_t>(c);
      } else if (k == "mode") {
        if (v != "exact" && v != "reordered") throw InputError("builtin:" + spec, "mode must be exact or reordered");
        mode = v;
      } else if (k == "mesh") {
        if (v != "sphere" && v != "cube" && v != "torus" && v != "quad")
          throw InputError("builtin:" + spec, "mesh must be sphere, cube, torus or quad");
        mesh = v;
      } else
        throw InputError("builtin:" + spec, "unknown parameter '" + k + "' (copies, mode, mesh)");
    }
    // Reordered copies are 3 corner rotations x up to 3 split levels: 9 distinct ones.
    if (mode == "reordered" && copies > 9)
      throw InputError("builtin:" + spec, "mode=reordered makes at most 9 distinct copies (copies in [1, 9])");
    return makeCoplanarScene(copies, mode == "exact", mesh);
  }
  if (b.name == "peelstack") {
    uint32_t front = 2, layers = 10, slices = 256;
    for (const auto& [k, v] : b.args) {
      if (k == "front")
        front = static_cast<uint32_t>(specNumber(spec, k, v, 0, 4));
      else if (k == "layers")
        layers = static_cast<uint32_t>(specNumber(spec, k, v, 1, 256));
      else if (k == "slices")
        slices = static_cast<uint32_t>(specNumber(spec, k, v, 3, 1024));
      else
        throw InputError("builtin:" + spec, "unknown parameter '" + k + "' (front, layers, slices)");
    }
    return makePeelStackScene(front, layers, slices, aspect);
  }
  if (b.name == "nurbs") {
    uint32_t level = 2;
    for (const auto& [k, v] : b.args) {
      if (k == "level") {
        const double x = specNumber(spec, k, v, 0, 6);
        if (x != std::floor(x)) throw InputError("builtin:" + spec, "level must be an integer in [0, 6]");
        level = static_cast<uint32_t>(x);
      } else {
        throw InputError("builtin:" + spec, "unknown parameter '" + k + "' (level)");
      }
    }
    return makeNurbsScene(level);
  }
  if (!b.args.empty()) throw InputError("builtin:" + spec, "this built-in scene takes no parameters");
  if (b.name == "threecubes") return makeThreeCubesScene();
  if (b.name == "selfcross") return makeSelfCrossingScene();
  if (b.name == "csgpair") return makeCsgPairScene();
  if (b.name == "cubeminus") return makeCubeMinusSphereScene();
  if (b.name == "thinplate") return makeThinPlateScene();
  const std::string& name = b.name;
  const char* text = name == "default" ? kDefaultScene
                     : name == "quads" ? kQuadsScene
                     : name == "cubes" ? kCubesScene
                                       : nullptr;
  if (!text)
    throw InputError(
        "builtin:" + name,
        "no built-in scene of that name (default, quads, cubes, synthetic, peelstack, coplanar, threecubes)");
  return parseScene(text, "<built-in:" + name + ">", ".");
}

}  // namespace strata
