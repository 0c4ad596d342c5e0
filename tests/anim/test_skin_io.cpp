// Skinning files: glTF 2.0 export (read back with tinygltf, an independent reader), the
// ground-truth Tmat / DMAT readers, E_RMS (eq. 2.7) known answers.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

// tinygltf's implementation is compiled once, in strata_core (engine/scene/gltf.cpp).
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include "anim/bones.h"
#include "anim/gltf_export.h"
#include "anim/skin_error.h"
#include "anim/skin_testdata.h"
#include "core/error.h"

namespace fs = std::filesystem;
using namespace strata::anim;

namespace {
fs::path tmp(const std::string& name) { return fs::temp_directory_path() / ("strata_skin_" + name); }
void write(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }

template <typename T>
const T* accessorData(const tinygltf::Model& m, int index) {
  const auto& a = m.accessors[static_cast<std::size_t>(index)];
  const auto& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  return reinterpret_cast<const T*>(m.buffers[static_cast<std::size_t>(v.buffer)].data.data() + v.byteOffset +
                                    a.byteOffset);
}

// Skin matrix of joint node `joint` at key k from the exported file: the global transform
// (the parent chain's TRS, animated channels overriding the node defaults) times the
// inverse bind matrix. Also checks that every animated scale is 1 (rigid joints).
Eigen::Matrix4d jointAt(const tinygltf::Model& m, int joint, int key, int skinJoint) {
  std::vector<int> parentOf(m.nodes.size(), -1);
  for (std::size_t p = 0; p < m.nodes.size(); ++p)
    for (int c : m.nodes[p].children) parentOf[static_cast<std::size_t>(c)] = static_cast<int>(p);
  auto localAt = [&](int node) {
    const auto& nd = m.nodes[static_cast<std::size_t>(node)];
    Eigen::Vector3d t(0, 0, 0), s(1, 1, 1);
    Eigen::Quaterniond r(1, 0, 0, 0);
    if (nd.translation.size() == 3) t = Eigen::Vector3d(nd.translation[0], nd.translation[1], nd.translation[2]);
    if (nd.rotation.size() == 4) r = Eigen::Quaterniond(nd.rotation[3], nd.rotation[0], nd.rotation[1], nd.rotation[2]);
    if (nd.scale.size() == 3) s = Eigen::Vector3d(nd.scale[0], nd.scale[1], nd.scale[2]);
    for (const auto& ch : m.animations[0].channels) {
      if (ch.target_node != node) continue;
      const auto& sm = m.animations[0].samplers[static_cast<std::size_t>(ch.sampler)];
      const float* out = accessorData<float>(m, sm.output);
      if (ch.target_path == "translation") t = Eigen::Vector3d(out[3 * key], out[3 * key + 1], out[3 * key + 2]);
      if (ch.target_path == "scale") s = Eigen::Vector3d(out[3 * key], out[3 * key + 1], out[3 * key + 2]);
      if (ch.target_path == "rotation")
        r = Eigen::Quaterniond(out[4 * key + 3], out[4 * key], out[4 * key + 1], out[4 * key + 2]);
    }
    EXPECT_LT((s - Eigen::Vector3d::Ones()).norm(), 1e-6) << "joint scale must be 1";
    Eigen::Matrix4d l = Eigen::Matrix4d::Identity();
    l.topLeftCorner<3, 3>() = r.normalized().toRotationMatrix() * s.asDiagonal();
    l.topRightCorner<3, 1>() = t;
    return l;
  };
  Eigen::Matrix4d g = Eigen::Matrix4d::Identity();
  for (int nd = joint; nd >= 0; nd = parentOf[static_cast<std::size_t>(nd)]) g = localAt(nd) * g;
  const float* ibm = accessorData<float>(m, m.skins[0].inverseBindMatrices) + 16 * skinJoint;
  Eigen::Matrix4d inv;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) inv(r, c) = ibm[4 * c + r];  // column-major
  return g * inv;
}

void checkExport(const fs::path& path, SkinModel model, FitMethod method, bool binary) {
  ChainOptions co;
  co.poses = 5;
  const SkinTestData d = makeRigidChain(co);
  FitOptions o;
  o.model = model;
  o.method = method;
  const SkinFit fit = fitSkin(d.anim, d.weights, o);
  const GltfExportReport rep = exportGltf(path.string(), fit, d.anim.faces, d.anim.rest, d.anim.poses);
  EXPECT_EQ(rep.projected, method == FitMethod::PoseToPose);
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const bool ok = binary ? loader.LoadBinaryFromFile(&m, &err, &warn, path.string())
                         : loader.LoadASCIIFromFile(&m, &err, &warn, path.string());
  ASSERT_TRUE(ok) << err;
  ASSERT_EQ(m.skins.size(), 1u);
  ASSERT_EQ(m.animations.size(), 1u);
  ASSERT_EQ(static_cast<int>(m.skins[0].joints.size()), fit.boneCount());
  const auto& prim = m.meshes[0].primitives[0];
  ASSERT_TRUE(prim.attributes.count("JOINTS_0") && prim.attributes.count("WEIGHTS_0"));
  EXPECT_EQ(static_cast<int>(m.accessors[static_cast<std::size_t>(prim.attributes.at("POSITION"))].count),
            d.anim.vertexCount());
  // Skin the exported rest pose with the exported joints (glTF's LBS) at key 3 and
  // compare with what the fit reproduces (the projection for p2p).
  const float* pos = accessorData<float>(m, prim.attributes.at("POSITION"));
  const auto* jnt = accessorData<std::uint16_t>(m, prim.attributes.at("JOINTS_0"));
  const float* wt = accessorData<float>(m, prim.attributes.at("WEIGHTS_0"));
  const int key = 3;
  std::vector<Eigen::Matrix4d> joints;
  for (std::size_t j = 0; j < m.skins[0].joints.size(); ++j)
    joints.push_back(jointAt(m, m.skins[0].joints[j], key, static_cast<int>(j)));
  // glTF skinning is LBS: for a rest-pose fit the exported bones blended linearly (also
  // for DQS, whose rigid bones are exported as they are); for p2p the fit's own poses.
  const Eigen::Matrix3Xd expect =
      method == FitMethod::PoseToPose ? reproduce(fit)[key] : skinLbs(fit.rest, fit.weights, fit.transforms[key]);
  double maxErr = 0;
  for (int v = 0; v < d.anim.vertexCount(); ++v) {
    Eigen::Matrix4d blend = Eigen::Matrix4d::Zero();
    for (int s = 0; s < 4; ++s) blend += double(wt[4 * v + s]) * joints[jnt[4 * v + s]];
    const Eigen::Vector4d p = blend * Eigen::Vector4d(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2], 1.0);
    maxErr = std::max(maxErr, (p.head<3>() - expect.col(v)).norm());
  }
  EXPECT_LT(maxErr, method == FitMethod::PoseToPose ? 0.1 : 1e-4) << path;  // p2p: projection error
}
}  // namespace

TEST(SkinGltf, RestPoseLbsExportReproducesTheFit) {
  checkExport(tmp("lbs.gltf"), SkinModel::Lbs, FitMethod::RestPose, false);
}
TEST(SkinGltf, RestPoseDqsExportAsGlb) { checkExport(tmp("dqs.glb"), SkinModel::Dqs, FitMethod::RestPose, true); }
TEST(SkinGltf, PoseToPoseExportIsProjected) {
  checkExport(tmp("p2p.gltf"), SkinModel::Lbs, FitMethod::PoseToPose, false);
}

TEST(SkinGltf, RejectsUnwritablePath) {
  const SkinTestData d = makeRigidChain({});
  const SkinFit fit = fitSkin(d.anim, d.weights, {});
  EXPECT_THROW(exportGltf("/nonexistent-dir/x.gltf", fit, d.anim.faces, d.anim.rest, d.anim.poses), strata::InputError);
}

TEST(SkinErrorMetric, KnownAnswers) {
  // Rest pose in a sphere of radius 2; A' = A + 0.02 on x of every vertex of 2 poses:
  // scaled by 1/2 the per-coordinate RMS is 0.01 / sqrt(3), E_RMS = 1000 * that.
  Eigen::Matrix3Xd rest(3, 2);
  rest << -2, 2, 0, 0, 0, 0;
  std::vector<Eigen::Matrix3Xd> a{rest, rest}, b = a;
  for (auto& p : b) p.row(0).array() += 0.02;
  const SkinError e = skinError(rest, a, b);
  EXPECT_NEAR(e.erms, 1000.0 * 0.01 / std::sqrt(3.0), 1e-9);
  // distortion: ||A - A'|| / ||A - E(A)||: 0.02 * 2 / (2 * 2) per pose -> 1 %.
  EXPECT_NEAR(e.distortion, 100.0 * std::sqrt(4 * 0.0004) / std::sqrt(2 * 8.0), 1e-9);
  EXPECT_NEAR(skinError(rest, a, a).erms, 0.0, 1e-15);
  // Scale invariance (the unit-sphere normalisation).
  std::vector<Eigen::Matrix3Xd> a10{10 * rest, 10 * rest}, b10{10 * b[0], 10 * b[1]};
  EXPECT_NEAR(skinError(10 * rest, a10, b10).erms, e.erms, 1e-9);
  EXPECT_THROW(skinError(rest, a, {rest}), strata::InputError);
}

TEST(SkinGroundTruthFiles, ReadsTmatAndDmat) {
  const fs::path t = tmp("a.Tmat");
  write(t, "1 0 0\n0 1 0\n0 0 1\n0.5 0 0\n 0 -1 0\n1 0 0\n0 0 1\n0 0 2\n");
  const BonePose b = readTmat(t.string());
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0](0, 3), 0.5);   // the 4th row is the translation
  EXPECT_EQ(b[1](1, 0), -1.0);  // M = T^T: row-vector convention transposed
  EXPECT_EQ(b[1](2, 3), 2.0);
  const fs::path dm = tmp("a.DMAT");
  write(dm, "2 3\n1 2 3 4 5 6\n");
  const Eigen::MatrixXd m = readDmat(dm.string());
  ASSERT_EQ(m.rows(), 3);
  ASSERT_EQ(m.cols(), 2);
  EXPECT_EQ(m(0, 1), 4.0);  // column-major
}

TEST(SkinGroundTruthFiles, RejectsMalformed) {
  const fs::path t = tmp("bad.Tmat");
  write(t, "1 0 0\n0 1\n");
  EXPECT_THROW(readTmat(t.string()), strata::InputError);
  write(t, "1 0 0\n0 1 0\n0 0 1\n");  // 3 rows: not a 4x3 stack
  EXPECT_THROW(readTmat(t.string()), strata::InputError);
  EXPECT_THROW(readTmat(tmp("missing.Tmat").string()), strata::InputError);
  const fs::path dm = tmp("bad.DMAT");
  write(dm, "2 3\n1 2 3\n");  // truncated
  EXPECT_THROW(readDmat(dm.string()), strata::InputError);
  write(dm, "x y\n");
  EXPECT_THROW(readDmat(dm.string()), strata::InputError);
}
