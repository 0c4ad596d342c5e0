#include "anim/gltf_export.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <nlohmann/json.hpp>

#include "anim/skin_error.h"
#include "core/error.h"

namespace strata::anim {
namespace {

using nlohmann::json;

class BufferBuilder {
 public:
  // Appends raw bytes 4-byte aligned and returns the bufferView index.
  int view(const void* data, std::size_t bytes, json& views, int target = 0) {
    while (bytes_.size() % 4) bytes_.push_back(0);
    json v = {{"buffer", 0}, {"byteOffset", bytes_.size()}, {"byteLength", bytes}};
    if (target) v["target"] = target;
    const auto* p = static_cast<const unsigned char*>(data);
    bytes_.insert(bytes_.end(), p, p + bytes);
    views.push_back(v);
    return static_cast<int>(views.size()) - 1;
  }
  std::vector<unsigned char>& bytes() { return bytes_; }

 private:
  std::vector<unsigned char> bytes_;
};

std::string base64(const std::vector<unsigned char>& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const unsigned v = (unsigned{in[i]} << 16) | (i + 1 < in.size() ? unsigned{in[i + 1]} << 8 : 0u) |
                       (i + 2 < in.size() ? unsigned{in[i + 2]} : 0u);
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < in.size() ? k[(v >> 6) & 63] : '=';
    out += i + 2 < in.size() ? k[v & 63] : '=';
  }
  return out;
}

// The skeleton's joint hierarchy from bone adjacency: bones b and c are adjacent by the
// number of mesh edges whose two vertices are dominated by b and c (plus the vertices
// that blend both); a maximum spanning tree (Prim) rooted at the bone dominating most
// vertices. Bones touching no other bone hang from the root. Returns parent[b] (-1: root).
std::vector<int> jointParents(const SkinFit& fit, const Eigen::Matrix3Xi& faces) {
  const int nb = fit.boneCount();
  const SkinWeights& w = fit.weights;
  const int n = w.vertexCount();
  std::vector<int> dom(static_cast<std::size_t>(n));
  std::vector<int> count(static_cast<std::size_t>(nb), 0);
  for (int j = 0; j < n; ++j) {
    dom[static_cast<std::size_t>(j)] = w.bone(w.dominantSlot(j), j);
    ++count[static_cast<std::size_t>(dom[static_cast<std::size_t>(j)])];
  }
  Eigen::MatrixXd adj = Eigen::MatrixXd::Zero(nb, nb);
  for (Eigen::Index f = 0; f < faces.cols(); ++f)
    for (int e = 0; e < 3; ++e) {
      const int a = dom[static_cast<std::size_t>(faces(e, f))],
                b = dom[static_cast<std::size_t>(faces((e + 1) % 3, f))];
      if (a != b) {
        adj(a, b) += 1;
        adj(b, a) += 1;
      }
    }
  for (int j = 0; j < n; ++j)
    for (int s = 0; s < kMaxInfluences; ++s)
      if (w.weight(s, j) > 0 && w.bone(s, j) != dom[static_cast<std::size_t>(j)]) {
        adj(w.bone(s, j), dom[static_cast<std::size_t>(j)]) += 1;
        adj(dom[static_cast<std::size_t>(j)], w.bone(s, j)) += 1;
      }
  const int root = static_cast<int>(std::max_element(count.begin(), count.end()) - count.begin());
  std::vector<int> parent(static_cast<std::size_t>(nb), root);
  std::vector<double> best(static_cast<std::size_t>(nb), -1.0);
  std::vector<char> in(static_cast<std::size_t>(nb), 0);
  parent[static_cast<std::size_t>(root)] = -1;
  in[static_cast<std::size_t>(root)] = 1;
  for (int b = 0; b < nb; ++b) best[static_cast<std::size_t>(b)] = adj(root, b);
  for (int step = 1; step < nb; ++step) {
    int next = -1;
    for (int b = 0; b < nb; ++b)
      if (!in[static_cast<std::size_t>(b)] &&
          (next < 0 || best[static_cast<std::size_t>(b)] > best[static_cast<std::size_t>(next)]))
        next = b;
    in[static_cast<std::size_t>(next)] = 1;
    for (int b = 0; b < nb; ++b)
      if (!in[static_cast<std::size_t>(b)] && adj(next, b) > best[static_cast<std::size_t>(b)] && adj(next, b) > 0) {
        best[static_cast<std::size_t>(b)] = adj(next, b);
        parent[static_cast<std::size_t>(b)] = next;
      }
  }
  return parent;
}

// A rigid transform x -> R x + t.
struct Rigid {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

void pushQuat(std::vector<float>& out, const Eigen::Quaterniond& q, const Eigen::Quaterniond* previous) {
  Eigen::Vector4d c = q.coeffs();                         // x y z w, glTF's order
  if (previous && previous->coeffs().dot(c) < 0) c = -c;  // shortest path between keys
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<float>(c[i]));
}

}  // namespace

GltfExportReport exportGltf(const std::string& path, const SkinFit& fit, const Eigen::Matrix3Xi& faces,
                            const Eigen::Matrix3Xd& originalRest, const std::vector<Eigen::Matrix3Xd>& originalPoses,
                            const GltfExportOptions& opt) {
  if (fit.poseCount() == 0 || fit.rest.cols() == 0) throw InputError(path, "nothing to export: empty fit");
  if (faces.cols() == 0 || faces.minCoeff() < 0 || faces.maxCoeff() >= fit.rest.cols())
    throw InputError(path, "faces are empty or index outside the mesh");
  if (!(opt.framesPerSecond > 0)) throw InputError(path, "frames per second must be > 0");
  GltfExportReport rep;
  rep.bones = fit.boneCount();
  rep.poses = fit.poseCount();

  // Per-bone rest -> pose transforms a glTF skin can hold: rigid (joints with unit scale).
  // A p2p fit is projected onto rest-pose bones (a rest-pose fit of its reproduction);
  // affine LBS bones are approximated by rigid ones (a rigid LBS fit with the same
  // weights to the affine fit's own poses), the exact matrices kept in the extras.
  std::vector<BonePose> bones = fit.transforms;
  rep.skeletal = fit.rigidBones();
  if (fit.method == FitMethod::PoseToPose || !fit.rigidBones()) {
    FitOptions o;
    o.model = fit.model;
    o.method = FitMethod::RestPose;
    o.transformKind = TransformKind::Rigid;
    o.regularization = fit.regularization;
    o.threads = fit.threads;
    bones = fitSkin(fit.rest, reproduce(fit), fit.weights, o).transforms;
    rep.projected = fit.method == FitMethod::PoseToPose;
  }
  for (auto& pose : bones)
    for (auto& m : pose) m = nearestRigid(m);  // exactly rigid (removes rounding)

  json doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", "strata-anim skin"}};
  json views = json::array(), accessors = json::array();
  BufferBuilder buf;
  auto accessor = [&](int view, int componentType, std::size_t count, const char* type) {
    accessors.push_back({{"bufferView", view}, {"componentType", componentType}, {"count", count}, {"type", type}});
    return static_cast<int>(accessors.size()) - 1;
  };
  const auto n = static_cast<std::size_t>(fit.rest.cols());

  std::vector<float> pos(3 * n);
  for (std::size_t j = 0; j < n; ++j)
    for (int c = 0; c < 3; ++c)
      pos[3 * j + static_cast<std::size_t>(c)] = static_cast<float>(fit.rest(c, static_cast<Eigen::Index>(j)));
  const int aPos = accessor(buf.view(pos.data(), pos.size() * 4, views, 34962), 5126, n, "VEC3");
  {
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
    for (std::size_t j = 0; j < n; ++j)
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], pos[3 * j + static_cast<std::size_t>(c)]);
        hi[c] = std::max(hi[c], pos[3 * j + static_cast<std::size_t>(c)]);
      }
    accessors[static_cast<std::size_t>(aPos)]["min"] = {lo.x(), lo.y(), lo.z()};
    accessors[static_cast<std::size_t>(aPos)]["max"] = {hi.x(), hi.y(), hi.z()};
  }

  std::vector<std::uint32_t> idx(faces.data(), faces.data() + faces.size());
  const int aIdx = accessor(buf.view(idx.data(), idx.size() * 4, views, 34963), 5125, idx.size(), "SCALAR");

  // JOINTS_0 / WEIGHTS_0 (glTF 2.0 3.7.3.3 and the validator's rules): a slot of weight 0
  // names joint 0 (else ACCESSOR_JOINTS_USED_ZERO_WEIGHT), no joint twice among the
  // non-zero slots (ACCESSOR_JOINTS_INDEX_DUPLICATE: duplicates are merged), weights
  // non-negative and summing to 1 in float (the largest absorbs the rounding).
  std::vector<std::uint16_t> joints(4 * n, 0);
  std::vector<float> weights(4 * n, 0.0f);
  if (fit.boneCount() > 65535) throw InputError(path, "more than 65535 bones");
  for (std::size_t j = 0; j < n; ++j) {
    const auto c = static_cast<Eigen::Index>(j);
    int used = 0;
    for (int s = 0; s < kMaxInfluences; ++s) {
      const double wv = fit.weights.weight(s, c);
      if (!(wv > 0)) continue;
      const auto b = static_cast<std::uint16_t>(fit.weights.bone(s, c));
      int at = -1;
      for (int u = 0; u < used; ++u)
        if (joints[4 * j + static_cast<std::size_t>(u)] == b) at = u;
      if (at < 0) {
        at = used++;
        joints[4 * j + static_cast<std::size_t>(at)] = b;
      }
      weights[4 * j + static_cast<std::size_t>(at)] += static_cast<float>(wv);
    }
    float* wj = &weights[4 * j];
    int big = 0;
    for (int s = 1; s < used; ++s)
      if (wj[s] > wj[big]) big = s;
    float rest = 0.0f;
    for (int s = 0; s < used; ++s)
      if (s != big) rest += wj[s];
    wj[big] = 1.0f - rest;
  }
  const int aJ = accessor(buf.view(joints.data(), joints.size() * 2, views, 34962), 5123, n, "VEC4");
  const int aW = accessor(buf.view(weights.data(), weights.size() * 4, views, 34962), 5126, n, "VEC4");

  // Skeleton: joint b is bound at the centroid c_b of the vertices it dominates (rest
  // pose), unrotated: inverse bind matrix = translate(-c_b). At key t its global transform
  // is G_b^t = M_b^t translate(c_b) (rotation R_b^t, translation M_b^t(c_b)), so the skin
  // matrix G_b^t IBM_b is the fitted M_b^t; each node stores its local part
  // (G_parent^t)^-1 G_b^t, rigid, scale 1. The hierarchy comes from bone adjacency.
  const auto nb = static_cast<std::size_t>(fit.boneCount());
  const std::vector<int> parent = jointParents(fit, faces);
  std::vector<Eigen::Vector3d> centre(nb, Eigen::Vector3d::Zero());
  {
    std::vector<double> mass(nb, 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      const auto c = static_cast<Eigen::Index>(j);
      const auto b = static_cast<std::size_t>(fit.weights.bone(fit.weights.dominantSlot(static_cast<int>(j)), c));
      centre[b] += fit.rest.col(c);
      mass[b] += 1.0;
    }
    const Eigen::Vector3d mid = fit.rest.rowwise().mean();
    for (std::size_t b = 0; b < nb; ++b) centre[b] = mass[b] > 0 ? Eigen::Vector3d(centre[b] / mass[b]) : mid;
  }
  std::vector<float> ibm(16 * nb, 0.0f);
  for (std::size_t b = 0; b < nb; ++b) {
    for (int i = 0; i < 4; ++i) ibm[16 * b + static_cast<std::size_t>(5 * i)] = 1.0f;
    for (int i = 0; i < 3; ++i) ibm[16 * b + 12 + static_cast<std::size_t>(i)] = static_cast<float>(-centre[b][i]);
  }
  const int aIbm = accessor(buf.view(ibm.data(), ibm.size() * 4, views), 5126, nb, "MAT4");

  const auto k = static_cast<std::size_t>(fit.poseCount());
  std::vector<float> times(k);
  for (std::size_t t = 0; t < k; ++t) times[t] = static_cast<float>(static_cast<double>(t) / opt.framesPerSecond);
  const int aTime = accessor(buf.view(times.data(), times.size() * 4, views), 5126, k, "SCALAR");
  accessors[static_cast<std::size_t>(aTime)]["min"] = {times.front()};
  accessors[static_cast<std::size_t>(aTime)]["max"] = {times.back()};

  auto global = [&](std::size_t t, std::size_t b) {
    Rigid g;
    g.r = bones[t][b].leftCols<3>();
    g.t = g.r * centre[b] + bones[t][b].col(3);
    return g;
  };
  auto local = [&](const Rigid& p, const Rigid& g) {  // p^-1 g
    Rigid l;
    l.r = p.r.transpose() * g.r;
    l.t = p.r.transpose() * (g.t - p.t);
    return l;
  };

  // Nodes: 0 = mesh, then joint b = node 1 + b.
  json nodes = json::array();
  nodes.push_back({{"name", "mesh"}, {"mesh", 0}, {"skin", 0}});
  std::vector<json> children(nb, json::array());
  int rootBone = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    if (parent[b] < 0)
      rootBone = static_cast<int>(b);
    else
      children[static_cast<std::size_t>(parent[b])].push_back(1 + b);
  }
  json jointList = json::array();
  json channels = json::array(), samplers = json::array();
  for (std::size_t b = 0; b < nb; ++b) {
    std::vector<float> tr, rot;
    Eigen::Quaterniond prev;
    for (std::size_t t = 0; t < k; ++t) {
      const Rigid g = global(t, b);
      const Rigid l = parent[b] < 0 ? g : local(global(t, static_cast<std::size_t>(parent[b])), g);
      for (int i = 0; i < 3; ++i) tr.push_back(static_cast<float>(l.t[i]));
      const Eigen::Quaterniond q = Eigen::Quaterniond(l.r).normalized();
      pushQuat(rot, q, t ? &prev : nullptr);
      prev = Eigen::Quaterniond(rot[rot.size() - 1], rot[rot.size() - 4], rot[rot.size() - 3], rot[rot.size() - 2]);
    }
    // Bind pose (what a viewer shows without the animation): the rest mesh.
    const Eigen::Vector3d bindT =
        parent[b] < 0 ? centre[b] : Eigen::Vector3d(centre[b] - centre[static_cast<std::size_t>(parent[b])]);
    json node = {{"name", "bone" + std::to_string(b)}, {"translation", {bindT.x(), bindT.y(), bindT.z()}}};
    if (!children[b].empty()) node["children"] = children[b];
    nodes.push_back(node);
    jointList.push_back(1 + b);
    auto channel = [&](const char* pathName, const std::vector<float>& data, const char* type) {
      const int out = accessor(buf.view(data.data(), data.size() * 4, views), 5126, k, type);
      samplers.push_back({{"input", aTime}, {"output", out}, {"interpolation", "LINEAR"}});
      channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", 1 + b}, {"path", pathName}}}});
    };
    channel("translation", tr, "VEC3");
    channel("rotation", rot, "VEC4");
  }
  {
    SkinFit shown = fit;
    shown.model = SkinModel::Lbs;
    shown.method = FitMethod::RestPose;
    shown.transforms = bones;
    rep.exportErms = skinError(originalRest, originalPoses, reproduce(shown)).erms;
  }
  json extras = {{"method", toString(fit.method)},
                 {"model", toString(fit.model)},
                 {"transforms", fit.rigidBones() ? "rigid" : "affine"},
                 {"skeletal", fit.rigidBones()}};
  if (!fit.rigidBones()) {
    extras["note"] =
        "affine LBS bones (scale, shear, reflections): not a skeleton. The joints animate a rigid approximation "
        "(rigid LBS fit, same weights, to the affine fit's poses); the exact rest-to-pose matrices are the accessor "
        "named by affineTransforms (poses x bones x 12 floats, rows of [N | t]).";
    if (fit.method == FitMethod::RestPose) {
      std::vector<float> q;
      for (const auto& pose : fit.transforms)
        for (const auto& m : pose)
          for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) q.push_back(static_cast<float>(m(r, c)));
      extras["affineTransforms"] = accessor(buf.view(q.data(), q.size() * 4, views), 5126, q.size(), "SCALAR");
    }
  }
  if (fit.method == FitMethod::PoseToPose) {
    std::vector<float> q;
    for (const auto& pose : fit.transforms)
      for (const auto& m : pose)
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 4; ++c) q.push_back(static_cast<float>(m(r, c)));
    extras["p2pTransforms"] = accessor(buf.view(q.data(), q.size() * 4, views), 5126, q.size(), "SCALAR");
    // Poses whose transforms map the rest pose (SkinFit::anchors; the chain restarts).
    json anchors = json::array();
    for (int t = 1; t < fit.poseCount(); ++t)
      if (fit.isAnchor(t)) anchors.push_back(t);
    extras["p2pAnchors"] = anchors;
  }

  doc["scene"] = 0;
  json scene;
  scene["nodes"] = {0, 1 + rootBone};
  doc["scenes"] = json::array({scene});
  doc["nodes"] = nodes;
  json prim;
  prim["attributes"] = {{"POSITION", aPos}, {"JOINTS_0", aJ}, {"WEIGHTS_0", aW}};
  prim["indices"] = aIdx;
  prim["mode"] = 4;
  json mesh;
  mesh["name"] = "skinned";
  mesh["primitives"] = json::array({prim});
  doc["meshes"] = json::array({mesh});
  json skin;
  skin["joints"] = jointList;
  skin["inverseBindMatrices"] = aIbm;
  skin["skeleton"] = 1 + rootBone;
  doc["skins"] = json::array({skin});
  json anim;
  anim["name"] = "fitted";
  anim["channels"] = channels;
  anim["samplers"] = samplers;
  doc["animations"] = json::array({anim});
  doc["extras"] = {{"strata", extras}};
  doc["accessors"] = accessors;
  doc["bufferViews"] = views;
  auto& bytes = buf.bytes();
  while (bytes.size() % 4) bytes.push_back(0);

  const bool glb = std::filesystem::path(path).extension() == ".glb";
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path, "cannot open for writing");
  if (glb) {
    json b;
    b["byteLength"] = bytes.size();
    doc["buffers"] = json::array({b});
    std::string js = doc.dump();
    while (js.size() % 4) js += ' ';
    const std::uint32_t total = static_cast<std::uint32_t>(12 + 8 + js.size() + 8 + bytes.size());
    const std::uint32_t header[3] = {0x46546C67u, 2u, total};
    const std::uint32_t jsonHead[2] = {static_cast<std::uint32_t>(js.size()), 0x4E4F534Au};
    const std::uint32_t binHead[2] = {static_cast<std::uint32_t>(bytes.size()), 0x004E4942u};
    out.write(reinterpret_cast<const char*>(header), sizeof header);
    out.write(reinterpret_cast<const char*>(jsonHead), sizeof jsonHead);
    out.write(js.data(), static_cast<std::streamsize>(js.size()));
    out.write(reinterpret_cast<const char*>(binHead), sizeof binHead);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  } else {
    json b;
    b["byteLength"] = bytes.size();
    b["uri"] = "data:application/octet-stream;base64," + base64(bytes);
    doc["buffers"] = json::array({b});
    out << doc.dump(1);
  }
  if (!out) throw InputError(path, "write failed");
  return rep;
}

}  // namespace strata::anim
