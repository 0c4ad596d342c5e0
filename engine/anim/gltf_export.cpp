#include "anim/gltf_export.h"

#include <cstring>
#include <filesystem>
#include <fstream>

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

struct Trs {
  Eigen::Vector3d t, s;
  Eigen::Quaterniond parentRot, childRot;
};

Trs decompose(const Affine34& m, bool rigidBone) {
  if (rigidBone) {  // DQS bones are rotations: no scale, the joint node stays identity
    Trs r;
    r.t = m.col(3);
    r.s = Eigen::Vector3d::Ones();
    r.parentRot = Eigen::Quaterniond(Eigen::Matrix3d(m.leftCols<3>())).normalized();
    r.childRot = Eigen::Quaterniond::Identity();
    return r;
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m.leftCols<3>(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU(), v = svd.matrixV();
  if (u.determinant() < 0) u.col(2) *= -1;
  if (v.determinant() < 0) v.col(2) *= -1;
  // With U, V rotations the diagonal of U^T N V holds the (signed) singular values.
  const Eigen::Vector3d s = (u.transpose() * m.leftCols<3>() * v).diagonal();
  Trs r;
  r.t = m.col(3);
  r.s = s;
  r.parentRot = Eigen::Quaterniond(u).normalized();
  r.childRot = Eigen::Quaterniond(Eigen::Matrix3d(v.transpose())).normalized();
  return r;
}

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

  // Per-bone rest -> pose transforms a glTF skin can hold.
  std::vector<BonePose> bones = fit.transforms;
  if (fit.method == FitMethod::PoseToPose) {
    FitOptions o;
    o.model = fit.model;
    o.method = FitMethod::RestPose;
    o.regularization = fit.regularization;
    bones = fitSkin(fit.rest, reproduce(fit), fit.weights, o).transforms;
    rep.projected = true;
  }
  {
    SkinFit shown = fit;
    shown.model = SkinModel::Lbs;
    shown.method = FitMethod::RestPose;
    shown.transforms = bones;
    rep.exportErms = skinError(originalRest, originalPoses, reproduce(shown)).erms;
  }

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
  const Eigen::Vector3f lo = fit.rest.rowwise().minCoeff().cast<float>(),
                        hi = fit.rest.rowwise().maxCoeff().cast<float>();
  accessors[static_cast<std::size_t>(aPos)]["min"] = {lo.x(), lo.y(), lo.z()};
  accessors[static_cast<std::size_t>(aPos)]["max"] = {hi.x(), hi.y(), hi.z()};

  std::vector<std::uint32_t> idx(faces.data(), faces.data() + faces.size());
  const int aIdx = accessor(buf.view(idx.data(), idx.size() * 4, views, 34963), 5125, idx.size(), "SCALAR");

  std::vector<std::uint16_t> joints(4 * n);
  std::vector<float> weights(4 * n);
  if (fit.boneCount() > 65535) throw InputError(path, "more than 65535 bones");
  for (std::size_t j = 0; j < n; ++j)
    for (int s = 0; s < kMaxInfluences; ++s) {
      joints[4 * j + static_cast<std::size_t>(s)] =
          static_cast<std::uint16_t>(fit.weights.bone(s, static_cast<Eigen::Index>(j)));
      weights[4 * j + static_cast<std::size_t>(s)] =
          static_cast<float>(fit.weights.weight(s, static_cast<Eigen::Index>(j)));
    }
  const int aJ = accessor(buf.view(joints.data(), joints.size() * 2, views, 34962), 5123, n, "VEC4");
  const int aW = accessor(buf.view(weights.data(), weights.size() * 4, views, 34962), 5126, n, "VEC4");

  const auto nb = static_cast<std::size_t>(fit.boneCount());
  std::vector<float> ibm(16 * nb, 0.0f);
  for (std::size_t b = 0; b < nb; ++b)
    for (int i = 0; i < 4; ++i) ibm[16 * b + static_cast<std::size_t>(5 * i)] = 1.0f;
  const int aIbm = accessor(buf.view(ibm.data(), ibm.size() * 4, views), 5126, nb, "MAT4");

  const auto k = static_cast<std::size_t>(fit.poseCount());
  std::vector<float> times(k);
  for (std::size_t t = 0; t < k; ++t) times[t] = static_cast<float>(static_cast<double>(t) / opt.framesPerSecond);
  const int aTime = accessor(buf.view(times.data(), times.size() * 4, views), 5126, k, "SCALAR");
  accessors[static_cast<std::size_t>(aTime)]["min"] = {times.front()};
  accessors[static_cast<std::size_t>(aTime)]["max"] = {times.back()};

  // Nodes: 0 = mesh, 1 = skeleton root, then per bone (parent, joint).
  json nodes = json::array();
  nodes.push_back({{"name", "mesh"}, {"mesh", 0}, {"skin", 0}});
  json rootChildren = json::array();
  for (std::size_t b = 0; b < nb; ++b) rootChildren.push_back(2 + 2 * b);
  nodes.push_back({{"name", "skeleton"}, {"children", rootChildren}});
  json jointList = json::array();
  json channels = json::array(), samplers = json::array();
  const std::string interp = fit.model == SkinModel::Dqs ? "LINEAR" : "STEP";
  for (std::size_t b = 0; b < nb; ++b) {
    std::vector<float> tr, rot, sc, crot;
    Eigen::Quaterniond prevP, prevC;
    for (std::size_t t = 0; t < k; ++t) {
      const Trs d = decompose(bones[t][b], fit.model == SkinModel::Dqs);
      for (int i = 0; i < 3; ++i) tr.push_back(static_cast<float>(d.t[i]));
      for (int i = 0; i < 3; ++i) sc.push_back(static_cast<float>(d.s[i]));
      pushQuat(rot, d.parentRot, t ? &prevP : nullptr);
      pushQuat(crot, d.childRot, t ? &prevC : nullptr);
      prevP = Eigen::Quaterniond(rot[rot.size() - 1], rot[rot.size() - 4], rot[rot.size() - 3], rot[rot.size() - 2]);
      prevC = Eigen::Quaterniond(crot[crot.size() - 1], crot[crot.size() - 4], crot[crot.size() - 3],
                                 crot[crot.size() - 2]);
    }
    const int parentNode = static_cast<int>(2 + 2 * b), jointNode = parentNode + 1;
    const Trs d0 = decompose(bones[0][b], fit.model == SkinModel::Dqs);
    nodes.push_back({{"name", "bone" + std::to_string(b) + "_frame"},
                     {"children", {jointNode}},
                     {"translation", {d0.t.x(), d0.t.y(), d0.t.z()}},
                     {"rotation", {rot[0], rot[1], rot[2], rot[3]}},
                     {"scale", {d0.s.x(), d0.s.y(), d0.s.z()}}});
    nodes.push_back({{"name", "bone" + std::to_string(b)}, {"rotation", {crot[0], crot[1], crot[2], crot[3]}}});
    jointList.push_back(jointNode);
    auto channel = [&](int node, const char* pathName, const std::vector<float>& data, const char* type) {
      const int out = accessor(buf.view(data.data(), data.size() * 4, views), 5126, k, type);
      samplers.push_back({{"input", aTime}, {"output", out}, {"interpolation", interp}});
      channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", pathName}}}});
    };
    channel(parentNode, "translation", tr, "VEC3");
    channel(parentNode, "rotation", rot, "VEC4");
    channel(parentNode, "scale", sc, "VEC3");
    if (fit.model == SkinModel::Lbs) channel(jointNode, "rotation", crot, "VEC4");
  }
  json extras = {{"method", toString(fit.method)}, {"model", toString(fit.model)}};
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
  scene["nodes"] = {0, 1};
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
  skin["skeleton"] = 1;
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
