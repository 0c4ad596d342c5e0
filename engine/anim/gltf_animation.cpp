// glTF animations baked to poses. tinygltf's implementation is compiled once, in strata_core
// (engine/scene/gltf.cpp), with the same configuration as here: images are neither decoded
// nor read, and a no-op image loader keeps embedded images from failing the load.
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#endif
#include <tiny_gltf.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#include "anim/gltf_animation.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <unordered_map>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/finite.h"
#include "scene/gltf_accessor.h"

namespace strata::anim {

namespace {

// Accessor `index` as doubles, `components` per element (scene/gltf_accessor.h: normalised
// integers mapped, sparse accessors applied), every value finite.
std::vector<double> readAccessor(const tinygltf::Model& m, int index, int& components, const std::string& src) {
  GltfAccessor a = readGltfAccessor(m, index, src, "animation data");
  for (double x : a.values)
    if (!std::isfinite(x)) throw InputError(src, "accessor " + std::to_string(index) + " holds a non-finite value");
  components = a.components;
  return std::move(a.values);
}

struct NodeState {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
  Eigen::Vector3d s = Eigen::Vector3d::Ones();
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  bool useMatrix = false;
  std::vector<double> weights;
};

struct Channel {
  int node = -1;
  std::string path;
  std::string interpolation;
  std::vector<double> times;
  std::vector<double> values;
  int width = 0;  // numbers per output element (4 for rotation, 3, or the morph target count)
};

// Samples a channel at time t (clamped to its range). Cubic spline outputs are
// (in-tangent, value, out-tangent) triples: Hermite between keys, as in the spec.
std::vector<double> sample(const Channel& c, double t) {
  const std::size_t k = c.times.size(), w = static_cast<std::size_t>(c.width);
  const bool cubic = c.interpolation == "CUBICSPLINE";
  const auto value = [&](std::size_t i, std::size_t part) {  // part: 0 in-tangent, 1 value, 2 out-tangent
    const std::size_t base = cubic ? (i * 3 + part) * w : i * w;
    return std::vector<double>(c.values.begin() + static_cast<long>(base),
                               c.values.begin() + static_cast<long>(base + w));
  };
  if (t <= c.times.front() || k == 1) return value(0, 1);
  if (t >= c.times.back()) return value(k - 1, 1);
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(c.times.begin(), c.times.end(), t) - c.times.begin()) - 1;
  const double t0 = c.times[i], t1 = c.times[i + 1], dt = t1 - t0;
  const double u = dt > 0 ? (t - t0) / dt : 0.0;
  std::vector<double> out(w);
  if (c.interpolation == "STEP") return value(i, 1);
  if (cubic) {
    const auto p0 = value(i, 1), m0 = value(i, 2), p1 = value(i + 1, 1), m1 = value(i + 1, 0);
    const double u2 = u * u, u3 = u2 * u;
    for (std::size_t j = 0; j < w; ++j)
      out[j] = (2 * u3 - 3 * u2 + 1) * p0[j] + (u3 - 2 * u2 + u) * dt * m0[j] + (-2 * u3 + 3 * u2) * p1[j] +
               (u3 - u2) * dt * m1[j];
    return out;
  }
  const auto a = value(i, 1), b = value(i + 1, 1);
  if (c.path == "rotation") {  // slerp
    Eigen::Quaterniond qa(a[3], a[0], a[1], a[2]), qb(b[3], b[0], b[1], b[2]);
    const Eigen::Quaterniond q = qa.normalized().slerp(u, qb.normalized());
    return {q.x(), q.y(), q.z(), q.w()};
  }
  for (std::size_t j = 0; j < w; ++j) out[j] = (1 - u) * a[j] + u * b[j];
  return out;
}

Eigen::Matrix4d localMatrix(const NodeState& n) {
  if (n.useMatrix) return n.matrix;
  Eigen::Affine3d a = Eigen::Affine3d::Identity();
  a.translate(n.t);
  a.rotate(n.r.normalized());
  a.scale(n.s);
  return a.matrix();
}

struct Primitive {
  int node = -1;
  int mesh = -1;
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::vector<Eigen::Vector3d>> targets;  // morph target position deltas
  std::vector<std::array<int, 4>> joints;
  std::vector<std::array<double, 4>> weights;
  std::vector<int> indices;
};

}  // namespace

MeshAnimation loadGltfAnimation(const std::string& path, const GltfBakeOptions& o) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                           void*) { return true; },
                        nullptr);
  std::string err, warn;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "no such glTF file");
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  // The scene loader's schema check (types of the common properties, negative offsets,
  // required extensions), so that both loaders refuse the same files with the same words.
  checkGltfSchemaOfFile(path, ext == ".glb");
  const bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                                : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  if (!ok || !err.empty()) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw InputError(path, "cannot load glTF: " + (err.empty() ? std::string("unknown error") : err));
  }

  // Node hierarchy: parents, with cycle protection.
  const std::size_t N = model.nodes.size();
  std::vector<int> parent(N, -1);
  for (std::size_t i = 0; i < N; ++i)
    for (int c : model.nodes[i].children) {
      if (c < 0 || static_cast<std::size_t>(c) >= N) throw InputError(path, "node child index out of range");
      if (parent[static_cast<std::size_t>(c)] >= 0)
        throw InputError(path, "node " + std::to_string(c) + " has two parents");
      parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
    }
  std::vector<int> depthOrder;  // parents before children; a cycle leaves nodes out
  {
    std::vector<int> depth(N, -1);
    for (std::size_t i = 0; i < N; ++i) {
      int d = 0, x = static_cast<int>(i);
      while (parent[static_cast<std::size_t>(x)] >= 0 && d <= static_cast<int>(N))
        x = parent[static_cast<std::size_t>(x)], ++d;
      if (d > static_cast<int>(N)) throw InputError(path, "node hierarchy has a cycle");
      depth[i] = d;
    }
    depthOrder.resize(N);
    for (std::size_t i = 0; i < N; ++i) depthOrder[i] = static_cast<int>(i);
    std::stable_sort(depthOrder.begin(), depthOrder.end(), [&](int a, int b) {
      return depth[static_cast<std::size_t>(a)] < depth[static_cast<std::size_t>(b)];
    });
  }
  std::vector<NodeState> rest(N);
  for (std::size_t i = 0; i < N; ++i) {
    const tinygltf::Node& n = model.nodes[i];
    NodeState& s = rest[i];
    for (const std::vector<double>* v : {&n.matrix, &n.translation, &n.rotation, &n.scale, &n.weights})
      for (double x : *v)
        if (!fitsFloat(x))
          throw InputError(path,
                           "node " + std::to_string(i) + " has a transform value that is not a finite 32-bit float");
    if (n.skin >= 0 && static_cast<std::size_t>(n.skin) >= model.skins.size())
      throw InputError(path, "node " + std::to_string(i) + " refers to skin " + std::to_string(n.skin) +
                                 ", which does not exist (the file has " + std::to_string(model.skins.size()) + ")");
    if (n.matrix.size() == 16) {
      s.useMatrix = true;
      for (int k = 0; k < 16; ++k) s.matrix(k % 4, k / 4) = n.matrix[static_cast<std::size_t>(k)];  // column-major
    }
    if (n.translation.size() == 3) s.t = Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]);
    if (n.rotation.size() == 4) s.r = Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    if (n.scale.size() == 3) s.s = Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]);
    s.weights = n.weights;
    if (s.weights.empty() && n.mesh >= 0 && static_cast<std::size_t>(n.mesh) < model.meshes.size())
      s.weights = model.meshes[static_cast<std::size_t>(n.mesh)].weights;
  }

  // Nodes of the scene.
  std::vector<char> inScene(N, 0);
  const int sceneIndex = model.defaultScene >= 0 ? model.defaultScene : 0;
  if (!model.scenes.empty()) {
    if (static_cast<std::size_t>(sceneIndex) >= model.scenes.size())
      throw InputError(path, "default scene out of range");
    std::vector<int> stack(model.scenes[static_cast<std::size_t>(sceneIndex)].nodes);
    for (std::size_t guard = 0; !stack.empty() && guard <= N; ++guard) {
      std::vector<int> next;
      for (int x : stack) {
        if (x < 0 || static_cast<std::size_t>(x) >= N) throw InputError(path, "scene node index out of range");
        if (inScene[static_cast<std::size_t>(x)]) continue;
        inScene[static_cast<std::size_t>(x)] = 1;
        for (int c : model.nodes[static_cast<std::size_t>(x)].children) next.push_back(c);
      }
      stack = std::move(next);
    }
  } else {
    std::fill(inScene.begin(), inScene.end(), 1);
  }

  // Triangle primitives.
  std::vector<Primitive> prims;
  for (std::size_t i = 0; i < N; ++i) {
    const tinygltf::Node& n = model.nodes[i];
    if (!inScene[i] || n.mesh < 0) continue;
    if (static_cast<std::size_t>(n.mesh) >= model.meshes.size()) throw InputError(path, "node mesh index out of range");
    for (const tinygltf::Primitive& p : model.meshes[static_cast<std::size_t>(n.mesh)].primitives) {
      if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != -1) continue;
      auto pos = p.attributes.find("POSITION");
      if (pos == p.attributes.end()) continue;
      Primitive q;
      q.node = static_cast<int>(i);
      q.mesh = n.mesh;
      int comps = 0;
      const std::vector<double> x = readAccessor(model, pos->second, comps, path);
      if (comps != 3) throw InputError(path, "POSITION is not VEC3");
      for (double c : x)
        if (!fitsFloat(c)) throw InputError(path, "a POSITION coordinate is not a finite 32-bit float");
      for (std::size_t v = 0; v < x.size() / 3; ++v) q.positions.emplace_back(x[3 * v], x[3 * v + 1], x[3 * v + 2]);
      const std::size_t V = q.positions.size();
      for (const auto& t : p.targets) {
        std::vector<Eigen::Vector3d> d(V, Eigen::Vector3d::Zero());
        auto tp = t.find("POSITION");
        if (tp != t.end()) {
          const std::vector<double> y = readAccessor(model, tp->second, comps, path);
          if (comps != 3 || y.size() != 3 * V)
            throw InputError(path, "morph target POSITION size differs from POSITION");
          for (std::size_t v = 0; v < V; ++v) d[v] = Eigen::Vector3d(y[3 * v], y[3 * v + 1], y[3 * v + 2]);
        }
        q.targets.push_back(std::move(d));
      }
      auto jt = p.attributes.find("JOINTS_0"), wt = p.attributes.find("WEIGHTS_0");
      if (n.skin >= 0 && jt != p.attributes.end() && wt != p.attributes.end()) {
        const std::vector<double> j = readAccessor(model, jt->second, comps, path);
        if (comps != 4 || j.size() != 4 * V) throw InputError(path, "JOINTS_0 is not one VEC4 per vertex");
        const std::vector<double> w = readAccessor(model, wt->second, comps, path);
        if (comps != 4 || w.size() != 4 * V) throw InputError(path, "WEIGHTS_0 is not one VEC4 per vertex");
        for (double jv : j)
          if (!(jv >= 0 && jv < 65536)) throw InputError(path, "a JOINTS_0 value is out of range");
        for (std::size_t v = 0; v < V; ++v) {
          q.joints.push_back({static_cast<int>(j[4 * v]), static_cast<int>(j[4 * v + 1]),
                              static_cast<int>(j[4 * v + 2]), static_cast<int>(j[4 * v + 3])});
          q.weights.push_back({w[4 * v], w[4 * v + 1], w[4 * v + 2], w[4 * v + 3]});
        }
      }
      if (p.indices >= 0) {
        const std::vector<double> idx = readAccessor(model, p.indices, comps, path);
        for (double d : idx) {
          if (d < 0 || d >= static_cast<double>(V)) throw InputError(path, "a primitive index is out of range");
          q.indices.push_back(static_cast<int>(d));
        }
      } else {
        for (std::size_t v = 0; v < V; ++v) q.indices.push_back(static_cast<int>(v));
      }
      q.indices.resize(q.indices.size() / 3 * 3);
      if (!q.indices.empty()) prims.push_back(std::move(q));
    }
  }
  if (prims.empty()) throw InputError(path, "no triangle primitives with positions in the scene");

  // Skins: joint nodes and inverse bind matrices.
  std::vector<std::vector<int>> skinJoints(model.skins.size());
  std::vector<std::vector<Eigen::Matrix4d>> inverseBind(model.skins.size());
  for (std::size_t s = 0; s < model.skins.size(); ++s) {
    const tinygltf::Skin& sk = model.skins[s];
    for (int j : sk.joints)
      if (j < 0 || static_cast<std::size_t>(j) >= N) throw InputError(path, "skin joint index out of range");
    skinJoints[s] = sk.joints;
    inverseBind[s].assign(sk.joints.size(), Eigen::Matrix4d::Identity());
    if (sk.inverseBindMatrices >= 0) {
      int comps = 0;
      const std::vector<double> m = readAccessor(model, sk.inverseBindMatrices, comps, path);
      if (comps != 16 || m.size() < 16 * sk.joints.size()) throw InputError(path, "inverseBindMatrices too short");
      for (std::size_t j = 0; j < sk.joints.size(); ++j)
        for (int k = 0; k < 16; ++k) inverseBind[s][j](k % 4, k / 4) = m[16 * j + static_cast<std::size_t>(k)];
    }
  }

  // Animation channels.
  std::vector<Channel> channels;
  double t0 = 0.0, t1 = 0.0;
  if (!model.animations.empty()) {
    if (o.animation < 0 || static_cast<std::size_t>(o.animation) >= model.animations.size())
      throw InputError(path, "animation " + std::to_string(o.animation) + " out of range (the file has " +
                                 std::to_string(model.animations.size()) + ")");
    const tinygltf::Animation& an = model.animations[static_cast<std::size_t>(o.animation)];
    bool first = true;
    for (std::size_t ci = 0; ci < an.channels.size(); ++ci) {
      const tinygltf::AnimationChannel& ch = an.channels[ci];
      const std::string what = "animation " + std::to_string(o.animation) + " channel " + std::to_string(ci);
      if (ch.sampler < 0 || static_cast<std::size_t>(ch.sampler) >= an.samplers.size())
        throw InputError(path, what + " refers to sampler " + std::to_string(ch.sampler) + ", which does not exist");
      // A channel without a node is allowed by the spec (an extension may target something
      // else); one aimed at a node that is not there is broken.
      if (ch.target_node < 0) continue;
      if (static_cast<std::size_t>(ch.target_node) >= N)
        throw InputError(path, what + " targets node " + std::to_string(ch.target_node) +
                                   ", which does not exist (the file has " + std::to_string(N) + " nodes)");
      if (ch.target_path != "translation" && ch.target_path != "rotation" && ch.target_path != "scale" &&
          ch.target_path != "weights")
        throw InputError(path, what + " has an unknown target path '" + ch.target_path +
                                   "' (translation, rotation, scale, weights)");
      const tinygltf::AnimationSampler& sm = an.samplers[static_cast<std::size_t>(ch.sampler)];
      Channel c;
      c.node = ch.target_node;
      c.path = ch.target_path;
      c.interpolation = sm.interpolation.empty() ? "LINEAR" : sm.interpolation;
      if (c.interpolation != "LINEAR" && c.interpolation != "STEP" && c.interpolation != "CUBICSPLINE")
        throw InputError(path, what + ": sampler " + std::to_string(ch.sampler) + " has an unknown interpolation '" +
                                   c.interpolation + "' (LINEAR, STEP, CUBICSPLINE)");
      int comps = 0;
      c.times = readAccessor(model, sm.input, comps, path);
      if (comps != 1)
        throw InputError(path, what + ": sampler " + std::to_string(ch.sampler) + " input (accessor " +
                                   std::to_string(sm.input) + ") must be SCALAR key times, it has " +
                                   std::to_string(comps) + " components");
      for (double t : c.times)
        if (!fitsFloat(t) || std::abs(t) > 1e7)
          throw InputError(path, what + ": a key time (" + std::to_string(t) + " s) is out of range (|t| <= 1e7 s)");
      c.values = readAccessor(model, sm.output, comps, path);
      if (c.times.empty()) continue;
      for (std::size_t i = 1; i < c.times.size(); ++i)
        if (c.times[i] < c.times[i - 1]) throw InputError(path, "animation key times are not increasing");
      const std::size_t keys = c.times.size() * (c.interpolation == "CUBICSPLINE" ? 3 : 1);
      if (c.values.size() % keys != 0) throw InputError(path, "animation output size does not match its keys");
      c.width = static_cast<int>(c.values.size() / keys);
      if ((c.path == "rotation" && c.width != 4) || ((c.path == "translation" || c.path == "scale") && c.width != 3))
        throw InputError(path, "animation output has the wrong width for '" + c.path + "'");
      t0 = first ? c.times.front() : std::min(t0, c.times.front());
      t1 = first ? c.times.back() : std::max(t1, c.times.back());
      first = false;
      channels.push_back(std::move(c));
    }
  }
  int P = o.poses;
  if (!(o.fps > 0) || !std::isfinite(o.fps)) throw InputError(path, "the baking rate (fps) must be a positive number");
  if (P <= 0) {
    // In double before the cast: a key time of 1e7 s at 24 fps is no int (and undefined as one).
    const double want = channels.empty() ? 1.0 : std::floor((t1 - t0) * o.fps) + 1.0;
    if (!(want <= static_cast<double>(o.maxPoses)))
      throw InputError(path, "too many poses to bake (the animation lasts " + std::to_string(t1 - t0) +
                                 " s: " + std::to_string(want) + " poses at " + std::to_string(o.fps) +
                                 " fps, at most " + std::to_string(o.maxPoses) + ")");
    P = static_cast<int>(want);
  }
  if (P > o.maxPoses) throw InputError(path, "too many poses to bake (" + std::to_string(P) + ")");

  // Evaluates all primitives at time t (or the rest state when t is NaN).
  const auto evaluate = [&](double t) {
    std::vector<NodeState> state = rest;
    if (!std::isnan(t))
      for (const Channel& c : channels) {
        const std::vector<double> v = sample(c, t);
        NodeState& s = state[static_cast<std::size_t>(c.node)];
        if (c.path == "translation")
          s.t = Eigen::Vector3d(v[0], v[1], v[2]), s.useMatrix = false;
        else if (c.path == "rotation")
          s.r = Eigen::Quaterniond(v[3], v[0], v[1], v[2]), s.useMatrix = false;
        else if (c.path == "scale")
          s.s = Eigen::Vector3d(v[0], v[1], v[2]), s.useMatrix = false;
        else if (c.path == "weights")
          s.weights = v;
      }
    std::vector<Eigen::Matrix4d> global(N, Eigen::Matrix4d::Identity());
    for (int i : depthOrder) {
      const Eigen::Matrix4d local = localMatrix(state[static_cast<std::size_t>(i)]);
      global[static_cast<std::size_t>(i)] =
          parent[static_cast<std::size_t>(i)] >= 0
              ? global[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])] * local
              : local;
    }
    std::vector<Eigen::Vector3d> out;
    for (const Primitive& q : prims) {
      const tinygltf::Node& n = model.nodes[static_cast<std::size_t>(q.node)];
      const std::vector<double>& w = state[static_cast<std::size_t>(q.node)].weights;
      const bool skinned = !q.joints.empty() && n.skin >= 0 && static_cast<std::size_t>(n.skin) < model.skins.size();
      std::vector<Eigen::Matrix4d> jm;
      if (skinned) {
        const auto s = static_cast<std::size_t>(n.skin);
        for (std::size_t j = 0; j < skinJoints[s].size(); ++j)
          jm.push_back(global[static_cast<std::size_t>(skinJoints[s][j])] * inverseBind[s][j]);
      }
      for (std::size_t v = 0; v < q.positions.size(); ++v) {
        Eigen::Vector3d p = q.positions[v];
        for (std::size_t k = 0; k < q.targets.size() && k < w.size(); ++k)
          p += w[k] * q.targets[k][v];  // morph targets
        Eigen::Vector4d h(p.x(), p.y(), p.z(), 1.0);
        Eigen::Vector4d r = Eigen::Vector4d::Zero();
        if (skinned) {  // linear blend skinning (eq. 2.3) with the file's weights
          double total = 0;
          for (int k = 0; k < 4; ++k) {
            const int j = q.joints[v][static_cast<std::size_t>(k)];
            const double wk = q.weights[v][static_cast<std::size_t>(k)];
            if (wk == 0.0) continue;
            if (j < 0 || static_cast<std::size_t>(j) >= jm.size())
              throw InputError(path, "a JOINTS_0 index is out of range");
            r += wk * (jm[static_cast<std::size_t>(j)] * h);
            total += wk;
          }
          r = total > 0 ? Eigen::Vector4d(r / total) : global[static_cast<std::size_t>(q.node)] * h;
        } else {
          r = global[static_cast<std::size_t>(q.node)] * h;
        }
        out.emplace_back(r.x(), r.y(), r.z());
      }
    }
    return out;
  };

  std::vector<Eigen::Vector3d> restPts = evaluate(std::numeric_limits<double>::quiet_NaN());
  std::vector<std::vector<Eigen::Vector3d>> posePts;
  for (int p = 0; p < P; ++p) {
    const double t = channels.empty() ? 0.0 : (P == 1 ? t0 : t0 + (t1 - t0) * p / (P - 1));
    posePts.push_back(evaluate(channels.empty() ? std::numeric_limits<double>::quiet_NaN() : t));
  }
  std::vector<int> tri;
  int offset = 0;
  for (const Primitive& q : prims) {
    for (int i : q.indices) tri.push_back(i + offset);
    offset += static_cast<int>(q.positions.size());
  }

  // Weld vertices with the same rest position and the same motion (attribute seams).
  const std::size_t V = restPts.size();
  std::vector<int> map(V);
  for (std::size_t v = 0; v < V; ++v) map[v] = static_cast<int>(v);
  if (o.weld) {
    Eigen::Vector3d lo = restPts[0], hi = restPts[0];
    for (const auto& x : restPts) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
    const double eps = 1e-6 * std::max((hi - lo).norm(), 1e-12);
    std::map<std::array<long long, 3>, std::vector<int>> cells;
    for (std::size_t v = 0; v < V; ++v) {
      const std::array<long long, 3> key = {std::llround(restPts[v].x() / eps), std::llround(restPts[v].y() / eps),
                                            std::llround(restPts[v].z() / eps)};
      auto& list = cells[key];
      for (int u : list) {
        bool same = true;
        for (int p = 0; p < P && same; ++p)
          same = (posePts[static_cast<std::size_t>(p)][v] -
                  posePts[static_cast<std::size_t>(p)][static_cast<std::size_t>(u)])
                     .norm() <= 10 * eps;
        if (same) {
          map[v] = u;
          break;
        }
      }
      if (map[v] == static_cast<int>(v)) list.push_back(static_cast<int>(v));
    }
  }
  std::vector<int> compact(V, -1);
  int next = 0;
  for (std::size_t v = 0; v < V; ++v)
    if (map[v] == static_cast<int>(v)) compact[v] = next++;
  MeshAnimation a;
  a.name = std::filesystem::path(path).stem().string();
  const auto fill = [&](const std::vector<Eigen::Vector3d>& pts) {
    Eigen::Matrix3Xd x(3, next);
    for (std::size_t v = 0; v < V; ++v)
      if (compact[v] >= 0) x.col(compact[v]) = pts[v];
    return x;
  };
  a.rest = fill(restPts);
  for (const auto& p : posePts) a.poses.push_back(fill(p));
  std::vector<Eigen::Vector3i> faces;
  for (std::size_t i = 0; i + 2 < tri.size(); i += 3) {
    const int f0 = compact[static_cast<std::size_t>(map[static_cast<std::size_t>(tri[i])])];
    const int f1 = compact[static_cast<std::size_t>(map[static_cast<std::size_t>(tri[i + 1])])];
    const int f2 = compact[static_cast<std::size_t>(map[static_cast<std::size_t>(tri[i + 2])])];
    if (f0 != f1 && f1 != f2 && f0 != f2) faces.emplace_back(f0, f1, f2);  // welding can collapse a sliver
  }
  a.faces.resize(3, static_cast<Eigen::Index>(faces.size()));
  for (std::size_t i = 0; i < faces.size(); ++i) a.faces.col(static_cast<Eigen::Index>(i)) = faces[i];
  validateAnimation(a, path);
  return a;
}

MeshAnimation loadAnimation(const std::string& path, const GltfBakeOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return loadObjSequence(path);
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (std::filesystem::is_regular_file(path, ec) && (ext == ".gltf" || ext == ".glb"))
    return loadGltfAnimation(path, options);
  if (std::filesystem::is_regular_file(path, ec))
    throw InputError(path, "not a folder of OBJ frames or a .gltf/.glb file (a single file must be glTF)");
  throw InputError(path, "not a folder of OBJ frames or a .gltf/.glb file (no such path)");
}

}  // namespace strata::anim
