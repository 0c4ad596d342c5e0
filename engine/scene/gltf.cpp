#include "scene/gltf.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

// tinygltf's implementation lives in this one translation unit of the engine. Textures are
// not needed: image loading is replaced by a callback that keeps nothing.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include "core/error.h"
#include "core/finite.h"
#include "scene/gltf_accessor.h"

namespace strata {

GltfAccessor readGltfAccessor(const tinygltf::Model& m, int index, const std::string& src, const std::string& what) {
  const std::string acc = "accessor " + std::to_string(index);
  if (index < 0 || index >= static_cast<int>(m.accessors.size()))
    throw InputError(src, what + " refers to " + acc + ", which does not exist");
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
  GltfAccessor out;
  out.count = a.count;
  out.componentType = a.componentType;
  out.components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  const int csize = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType));
  if (out.components <= 0 || csize <= 0) throw InputError(src, what + ": " + acc + " has a bad type");
  if (out.count > (std::size_t(1) << 28)) throw InputError(src, what + ": " + acc + " is too large");
  const std::size_t comps = static_cast<std::size_t>(out.components);
  out.values.assign(out.count * comps, 0.0);
  const auto decode = [&](const unsigned char* p) -> double {
    switch (a.componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float f;
        std::memcpy(&f, p, 4);
        return f;
      }
      case TINYGLTF_COMPONENT_TYPE_DOUBLE: {
        double d;
        std::memcpy(&d, p, 8);
        return d;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return a.normalized ? *p / 255.0 : *p;
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const auto v = static_cast<signed char>(*p);
        return a.normalized ? std::max(v / 127.0, -1.0) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v;
        std::memcpy(&v, p, 2);
        return a.normalized ? v / 65535.0 : v;
      }
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t v;
        std::memcpy(&v, p, 2);
        return a.normalized ? std::max(v / 32767.0, -1.0) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t v;
        std::memcpy(&v, p, 4);
        return v;
      }
      case TINYGLTF_COMPONENT_TYPE_INT: {
        int32_t v;
        std::memcpy(&v, p, 4);
        return v;
      }
      default:
        throw InputError(src,
                         what + ": " + acc + " has an unsupported component type " + std::to_string(a.componentType));
    }
  };
  // Calls store(i, bytes of element i) for `count` elements of `elemBytes` at `byteOffset`
  // into buffer view `viewIndex`, after checking they lie inside the view and its buffer.
  const auto readView = [&](int viewIndex, std::size_t byteOffset, std::size_t count, std::size_t elemBytes,
                            const auto& store) {
    if (viewIndex < 0 || viewIndex >= static_cast<int>(m.bufferViews.size()))
      throw InputError(src, what + ": " + acc + " has no valid bufferView");
    const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(viewIndex)];
    if (v.buffer < 0 || v.buffer >= static_cast<int>(m.buffers.size()))
      throw InputError(src, what + ": bufferView " + std::to_string(viewIndex) + " has no valid buffer");
    const std::vector<unsigned char>& data = m.buffers[static_cast<std::size_t>(v.buffer)].data;
    const std::size_t stride = v.byteStride ? v.byteStride : elemBytes;
    if (count == 0) return;
    const std::size_t need = byteOffset + stride * (count - 1) + elemBytes;
    if (v.byteOffset + v.byteLength > data.size() || need > v.byteLength)
      throw InputError(src, what + ": " + acc + " reads past the end of its buffer (" + std::to_string(data.size()) +
                                " bytes; missing or short .bin?)");
    const unsigned char* base = data.data() + v.byteOffset + byteOffset;
    for (std::size_t i = 0; i < count; ++i) store(i, base + i * stride);
  };
  const std::size_t elemBytes = comps * static_cast<std::size_t>(csize);
  // Without a bufferView the accessor is zeros (glTF 2.0, 3.6.2.1), sparse values aside.
  if (a.bufferView >= 0)
    readView(a.bufferView, a.byteOffset, out.count, elemBytes, [&](std::size_t i, const unsigned char* p) {
      for (std::size_t c = 0; c < comps; ++c) out.values[i * comps + c] = decode(p + c * csize);
    });
  if (a.sparse.isSparse) {
    const std::size_t sn = static_cast<std::size_t>(std::max(a.sparse.count, 0));
    std::vector<std::size_t> idx(sn);
    const int isize = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.sparse.indices.componentType));
    if (isize != 1 && isize != 2 && isize != 4)
      throw InputError(src, what + ": " + acc + " has a bad sparse index type");
    readView(a.sparse.indices.bufferView, static_cast<std::size_t>(a.sparse.indices.byteOffset), sn,
             static_cast<std::size_t>(isize), [&](std::size_t i, const unsigned char* p) {
               uint32_t v = 0;
               if (isize == 1) {
                 v = *p;
               } else if (isize == 2) {
                 uint16_t s;
                 std::memcpy(&s, p, 2);
                 v = s;
               } else {
                 std::memcpy(&v, p, 4);
               }
               idx[i] = v;
             });
    readView(a.sparse.values.bufferView, static_cast<std::size_t>(a.sparse.values.byteOffset), sn, elemBytes,
             [&](std::size_t i, const unsigned char* p) {
               if (idx[i] >= out.count) throw InputError(src, what + ": " + acc + " has a sparse index out of range");
               for (std::size_t c = 0; c < comps; ++c) out.values[idx[i] * comps + c] = decode(p + c * csize);
             });
  }
  return out;
}

namespace {

bool ignoreImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

// A node's local matrix. Every TRS or matrix number must be a float (checked before the
// cast: 1e39 is a double but no float) and so must the composed matrix.
glm::mat4 nodeMatrix(const tinygltf::Node& n, int index, const std::string& src) {
  const auto check = [&](const std::vector<double>& v, const char* what) {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!fitsFloat(v[i]))
        throw InputError(src, "node " + std::to_string(index) + " " + what + "[" + std::to_string(i) +
                                  "] is not a finite 32-bit float");
  };
  check(n.matrix, "matrix");
  check(n.translation, "translation");
  check(n.rotation, "rotation");
  check(n.scale, "scale");
  if (n.matrix.size() == 16) {
    glm::mat4 m;
    for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = static_cast<float>(n.matrix[i]);
    return m;
  }
  glm::mat4 m(1.0f);
  if (n.translation.size() == 3)
    m = glm::translate(m, glm::vec3(static_cast<float>(n.translation[0]), static_cast<float>(n.translation[1]),
                                    static_cast<float>(n.translation[2])));
  if (n.rotation.size() == 4)
    m *= glm::mat4_cast(glm::quat(static_cast<float>(n.rotation[3]), static_cast<float>(n.rotation[0]),
                                  static_cast<float>(n.rotation[1]), static_cast<float>(n.rotation[2])));
  if (n.scale.size() == 3)
    m = glm::scale(
        m, glm::vec3(static_cast<float>(n.scale[0]), static_cast<float>(n.scale[1]), static_cast<float>(n.scale[2])));
  return m;
}

void appendPrimitive(const tinygltf::Model& model, const tinygltf::Primitive& prim, const glm::mat4& world,
                     const std::string& src, const std::string& what, Mesh& out) {
  auto pos = prim.attributes.find("POSITION");
  if (pos == prim.attributes.end()) throw InputError(src, what + " has no POSITION attribute");
  const GltfAccessor pv = readGltfAccessor(model, pos->second, src, what + " POSITION");
  if (pv.components != 3 || pv.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
    throw InputError(src, what + " POSITION is not a float VEC3 accessor");
  const uint32_t base = static_cast<uint32_t>(out.positions.size());
  // In double: a large scale (1e20) overflows a float inverse but not the normals' direction.
  const glm::dmat3 normalMat = glm::transpose(glm::inverse(glm::dmat3(world)));
  for (size_t i = 0; i < pv.count; ++i) {
    if (!fitsFloat(pv.at(i, 0)) || !fitsFloat(pv.at(i, 1)) || !fitsFloat(pv.at(i, 2)))
      throw InputError(src, what + " vertex " + std::to_string(i) + " has a non-finite coordinate (NaN or Inf)");
    const glm::vec3 p(pv.at(i, 0), pv.at(i, 1), pv.at(i, 2));
    const glm::vec3 w(world * glm::vec4(p, 1.0f));
    if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z))
      throw InputError(
          src, what + " vertex " + std::to_string(i) + " is out of the 32-bit float range after its node transform");
    out.positions.push_back(w);
  }
  auto nrm = prim.attributes.find("NORMAL");
  bool haveNormals = false;
  if (nrm != prim.attributes.end()) {
    const GltfAccessor nv = readGltfAccessor(model, nrm->second, src, what + " NORMAL");
    if (nv.count != pv.count || nv.components != 3)
      throw InputError(src, what + " NORMAL count or type does not match POSITION");
    bool finite = true;
    for (size_t i = 0; i < nv.count && finite; ++i)
      finite = fitsFloat(nv.at(i, 0)) && fitsFloat(nv.at(i, 1)) && fitsFloat(nv.at(i, 2));
    if (!finite) throw InputError(src, what + " NORMAL has a non-finite value");
    for (size_t i = 0; i < nv.count; ++i) {
      const glm::dvec3 n = normalMat * glm::dvec3(nv.at(i, 0), nv.at(i, 1), nv.at(i, 2));
      const double len = glm::length(n);
      out.normals.push_back(len > 0.0 && std::isfinite(len) ? glm::vec3(n / len) : glm::vec3(0.0f));
    }
    haveNormals = true;
  }
  if (!haveNormals) out.normals.resize(out.positions.size(), glm::vec3(0.0f));  // recomputed below

  std::vector<uint32_t> idx;
  if (prim.indices >= 0) {
    const GltfAccessor iv = readGltfAccessor(model, prim.indices, src, what + " indices");
    if (iv.components != 1 || (iv.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                               iv.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                               iv.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
      throw InputError(src, what + " indices are not an unsigned scalar accessor");
    for (size_t i = 0; i < iv.count; ++i) {
      const double v = iv.at(i, 0);
      if (v >= static_cast<double>(pv.count))
        throw InputError(src, what + " index " + std::to_string(i) + " = " + std::to_string(static_cast<long long>(v)) +
                                  " is out of range (" + std::to_string(pv.count) + " vertices)");
      idx.push_back(static_cast<uint32_t>(v));
    }
  } else {
    for (size_t i = 0; i < pv.count; ++i) idx.push_back(static_cast<uint32_t>(i));
  }
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  auto tri = [&](uint32_t a, uint32_t b, uint32_t c) {
    out.indices.insert(out.indices.end(), {base + a, base + b, base + c});
  };
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (idx.size() % 3 != 0) throw InputError(src, what + " has a triangle list whose length is not a multiple of 3");
    for (size_t i = 0; i + 2 < idx.size(); i += 3) tri(idx[i], idx[i + 1], idx[i + 2]);
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (size_t i = 0; i + 2 < idx.size(); ++i)
      if (i % 2 == 0)
        tri(idx[i], idx[i + 1], idx[i + 2]);
      else
        tri(idx[i + 1], idx[i], idx[i + 2]);
  } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    for (size_t i = 1; i + 1 < idx.size(); ++i) tri(idx[0], idx[i], idx[i + 1]);
  } else {
    throw InputError(src, what + " uses primitive mode " + std::to_string(mode) +
                              " (points or lines); only triangle meshes can be rendered");
  }
}

// tinygltf accepts many schema violations in fields it does not need (a number where a name
// belongs, a string where an object does). A file that breaks the schema is broken: check
// the types of the common properties before loading, and name the JSON path at fault.
void checkSchema(const nlohmann::json& j, const std::string& where, const std::string& key, const std::string& src) {
  auto fail = [&](const std::string& what) { throw InputError(src, "invalid glTF: " + where + " " + what); };
  if (key == "extensions" || key == "extras") return;
  if (key == "name" || key == "uri" || key == "mimeType" || key == "generator" || key == "version")
    if (!j.is_string()) fail("must be a string");
  if (key == "index" || key == "texCoord" || key == "bufferView" || key == "buffer" || key == "count" ||
      key == "byteOffset" || key == "byteLength" || key == "byteStride" || key == "mesh" || key == "skin" ||
      key == "camera" || key == "material" || key == "indices" || key == "source" || key == "sampler" || key == "scene")
    if (!j.is_number_unsigned() && !(j.is_number_integer() && j.get<long long>() >= 0))
      fail("must be a non-negative integer");
  if (key == "scale" || key == "strength" || key == "alphaCutoff" || key == "metallicFactor" ||
      key == "roughnessFactor")
    if (!j.is_number() && !(key == "scale" && j.is_array())) fail("must be a number");
  if (key == "pbrMetallicRoughness" || key == "normalTexture" || key == "occlusionTexture" ||
      key == "emissiveTexture" || key == "baseColorTexture" || key == "metallicRoughnessTexture" ||
      key == "attributes" || key == "asset")
    if (!j.is_object()) fail("must be an object");
  if (key == "primitives" || key == "nodes" || key == "children" || key == "meshes" || key == "accessors" ||
      key == "bufferViews" || key == "buffers" || key == "materials" || key == "textures" || key == "images" ||
      key == "scenes" || key == "samplers" || key == "targets" || key == "weights" || key == "translation" ||
      key == "rotation" || key == "matrix")
    if (!j.is_array()) fail("must be an array");
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) checkSchema(it.value(), where + "." + it.key(), it.key(), src);
  } else if (j.is_array() && key != "targets") {
    for (size_t i = 0; i < j.size(); ++i) checkSchema(j[i], where + "[" + std::to_string(i) + "]", "", src);
  }
}

}  // namespace

void checkGltfSchemaOfFile(const std::string& path, bool binary) {
  std::ifstream f(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), {});
  std::string text = bytes;
  if (binary) {
    // GLB: 12-byte header, then the JSON chunk (length, type 'JSON', data).
    if (bytes.size() < 20) throw InputError(path, "invalid glTF: truncated GLB header");
    uint32_t len = 0;
    std::memcpy(&len, bytes.data() + 12, 4);
    if (20 + static_cast<size_t>(len) > bytes.size()) throw InputError(path, "invalid glTF: truncated GLB JSON chunk");
    text = bytes.substr(20, len);
  }
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) throw InputError(path, "invalid glTF: the JSON does not parse");
  if (!j.is_object()) throw InputError(path, "invalid glTF: the top level is not a JSON object");
  checkSchema(j, "$", "", path);
  // Required extensions first: tinygltf fails on a Draco mesh with an unrelated accessor
  // error ("invalid bufferView") before the extension could be named.
  if (j.contains("extensionsRequired") && j["extensionsRequired"].is_array())
    for (const auto& e : j["extensionsRequired"])
      if (e.is_string()) throw InputError(path, "extension " + e.get<std::string>() + " is not supported");
  if (j.contains("extensionsUsed") && j["extensionsUsed"].is_array())
    for (const auto& e : j["extensionsUsed"])
      if (e.is_string() &&
          (e.get<std::string>() == "KHR_draco_mesh_compression" || e.get<std::string>() == "EXT_meshopt_compression"))
        throw InputError(path, "extension " + e.get<std::string>() + " is not supported");
}

namespace {
// alphaMode of one primitive (glTF 2.0 3.9.4: OPAQUE, MASK with alphaCutoff, BLEND).
void summarizeMaterial(const tinygltf::Model& model, const tinygltf::Primitive& prim, const std::string& src,
                       GltfMaterialSummary& out) {
  if (prim.material < 0) return;  // the default material: OPAQUE
  if (prim.material >= static_cast<int>(model.materials.size()))
    throw InputError(src, "a primitive refers to material " + std::to_string(prim.material) + ", which does not exist");
  const tinygltf::Material& m = model.materials[prim.material];
  const double a = m.pbrMetallicRoughness.baseColorFactor.size() == 4 ? m.pbrMetallicRoughness.baseColorFactor[3] : 1.0;
  const std::string where = "material " + std::to_string(prim.material) + " ('" + m.name + "')";
  if (!(a >= 0.0 && a <= 1.0)) throw InputError(src, where + ": baseColorFactor alpha must be in [0, 1]");
  if (m.alphaMode == "BLEND") {
    out.blendAlpha = out.mode == GltfMaterialSummary::Mode::Blend ? std::min(out.blendAlpha, float(a)) : float(a);
    out.mode = GltfMaterialSummary::Mode::Blend;
  } else if (m.alphaMode == "MASK") {
    if (out.mode == GltfMaterialSummary::Mode::Opaque) out.mode = GltfMaterialSummary::Mode::Mask;
    if (a < m.alphaCutoff) ++out.masked;
  } else if (m.alphaMode != "OPAQUE" && !m.alphaMode.empty()) {
    throw InputError(src, where + ": unknown alphaMode '" + m.alphaMode + "' (OPAQUE, MASK, BLEND)");
  }
}
}  // namespace

Mesh loadGltf(const std::string& path, GltfMaterialSummary* materials) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "cannot open file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "is a directory, not a glTF file");
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&ignoreImage, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const bool binary = std::filesystem::path(path).extension() == ".glb";
  checkGltfSchemaOfFile(path, binary);
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                         : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  if (!ok || !err.empty()) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw InputError(path, "invalid glTF: " + (err.empty() ? std::string("parse failed") : err));
  }
  for (const std::string& ext : model.extensionsRequired)
    throw InputError(path, "extension " + ext + " is not supported");

  Mesh out;
  out.name = std::filesystem::path(path).filename().string();
  std::vector<int> state(model.nodes.size(), 0);  // 0 unvisited, 1 on the stack, 2 done
  std::function<void(int, const glm::mat4&)> visit = [&](int n, const glm::mat4& parent) {
    if (n < 0 || n >= static_cast<int>(model.nodes.size()))
      throw InputError(path, "refers to node " + std::to_string(n) + ", which does not exist");
    if (state[n] == 1)
      throw InputError(path, "node " + std::to_string(n) + " is its own ancestor (a cycle in the node hierarchy)");
    if (state[n] == 2) throw InputError(path, "node " + std::to_string(n) + " has more than one parent");
    state[n] = 1;
    const tinygltf::Node& node = model.nodes[n];
    const glm::mat4 world = parent * nodeMatrix(node, n, path);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        if (!std::isfinite(world[c][r]))
          throw InputError(path, "node " + std::to_string(n) +
                                     ": its world transform (with its parents') is not finite in 32-bit floats");
    if (node.mesh >= 0) {
      if (node.mesh >= static_cast<int>(model.meshes.size()))
        throw InputError(path, "node " + std::to_string(n) + " refers to mesh " + std::to_string(node.mesh) +
                                   ", which does not exist");
      const tinygltf::Mesh& mesh = model.meshes[node.mesh];
      for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        if (materials) summarizeMaterial(model, mesh.primitives[p], path, *materials);
        appendPrimitive(model, mesh.primitives[p], world, path,
                        "mesh " + std::to_string(node.mesh) + " ('" + mesh.name + "') primitive " + std::to_string(p),
                        out);
      }
    }
    for (int c : node.children) visit(c, world);
    state[n] = 2;
  };
  std::vector<int> roots;
  if (model.defaultScene >= 0 && model.defaultScene < static_cast<int>(model.scenes.size())) {
    roots = model.scenes[model.defaultScene].nodes;
  } else if (!model.scenes.empty()) {
    roots = model.scenes[0].nodes;
  } else {
    std::vector<bool> isChild(model.nodes.size(), false);
    for (const auto& node : model.nodes)
      for (int c : node.children)
        if (c >= 0 && c < static_cast<int>(isChild.size())) isChild[c] = true;
    for (size_t i = 0; i < model.nodes.size(); ++i)
      if (!isChild[i]) roots.push_back(static_cast<int>(i));
  }
  for (int r : roots) visit(r, glm::mat4(1.0f));
  if (out.indices.empty()) throw InputError(path, "contains no triangle meshes to render");
  // Normals: keep the file's where all primitives had them, else recompute them all.
  bool anyZero = false;
  for (const auto& n : out.normals) anyZero = anyZero || (n == glm::vec3(0.0f));
  if (anyZero) computeNormals(out);
  validateMesh(out, path);
  return out;
}

}  // namespace strata
