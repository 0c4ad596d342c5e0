// The GPU skinning pass (passes/skinning, shaders/skin.comp) against the CPU reference of
// engine/anim: LBS (eq. 2.3) and DQS (eq. 2.5) on a procedural rigid chain and on a mesh
// with random weights and bones, pose-to-pose playback in place (eq. 4.9-4.11), and the
// pass in a full graph (skin -> zbuffer -> readback) on lavapipe with validation on.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>

#include <Eigen/Geometry>

#include "anim/fitting.h"
#include "anim/skin_testdata.h"
#include "anim/skinning.h"
#include "common/readback.h"
#include "common/scene_gpu.h"
#include "core/error.h"
#include "gpu/graph_executor.h"
#include "gpu_test.h"
#include "scene/mesh.h"
#include "scene/scene.h"
#include "skinning/skinning_pass.h"
#include "zbuffer/zbuffer_pass.h"

using namespace strata;
using strata::testing::GpuTest;

namespace {

std::vector<float> flatten(const std::vector<glm::vec3>& v) {
  std::vector<float> out;
  for (const glm::vec3& p : v) out.insert(out.end(), {p.x, p.y, p.z});
  return out;
}

passes::SkinningInput makeInput(passes::SkinningModel model, const std::vector<float>& rest,
                                const std::vector<float>& normals, const anim::GpuInfluences& inf, int bones,
                                const std::vector<std::vector<float>>& frames) {
  passes::SkinningInput in;
  in.model = model;
  in.restPositions = rest;
  in.restNormals = normals;
  in.bones = inf.bone;
  in.weights = inf.weight;
  in.boneCount = static_cast<uint32_t>(bones);
  for (const auto& f : frames) in.frames.insert(in.frames.end(), f.begin(), f.end());
  return in;
}

// Runs a graph with only the skin pass into a standalone imported vertex buffer and
// returns the 6 floats per vertex it wrote, for frame `frame`.
std::vector<float> skinOnGpu(gpu::Context& ctx, passes::SkinningPass& skin, uint32_t frame, bool* culled = nullptr) {
  gpu::Buffer out(ctx, {"skinned", static_cast<VkDeviceSize>(skin.vertexCount()) * 24,
                        VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT});
  graph::Graph g;
  const auto h = skin.importInto(g);
  const auto target = g.importBuffer("skinned", {out.size()});
  skin.build(g, h, target, 0);
  gpu::GraphExecutor ex(ctx, g);
  skin.bind(ex, h);
  ex.bind(target, out);
  skin.setFrame(frame);
  ex.run();
  if (culled) *culled = g.findPass("skin")->culled;
  const std::vector<uint8_t> bytes = out.download();
  std::vector<float> f(bytes.size() / 4);
  std::memcpy(f.data(), bytes.data(), f.size() * 4);
  return f;
}

// Largest |gpu - ref| over positions (ref: 3 floats per vertex) relative to the extent.
double maxPositionError(const std::vector<float>& gpu, const std::vector<float>& ref) {
  double e = 0;
  for (size_t v = 0; v < ref.size() / 3; ++v)
    for (size_t i = 0; i < 3; ++i) e = std::max(e, std::abs(static_cast<double>(gpu[6 * v + i]) - ref[3 * v + i]));
  return e;
}
double maxPositionError(const std::vector<float>& gpu, const Eigen::Matrix3Xd& ref) {
  double e = 0;
  for (int v = 0; v < ref.cols(); ++v)
    for (int i = 0; i < 3; ++i)
      e = std::max(e, std::abs(gpu[6 * static_cast<size_t>(v) + static_cast<size_t>(i)] - ref(i, v)));
  return e;
}
// Angle-free normal error: largest |n_gpu - n_ref| (both unit).
double maxNormalError(const std::vector<float>& gpu, const std::vector<Eigen::Vector3d>& ref) {
  double e = 0;
  for (size_t v = 0; v < ref.size(); ++v)
    for (int i = 0; i < 3; ++i) e = std::max(e, std::abs(gpu[6 * v + 3 + static_cast<size_t>(i)] - ref[v][i]));
  return e;
}

// CPU reference normals from the engine's blends, with the packed (dominant-first) slot
// order so DQS uses the same antipodality pivot as the shader.
std::vector<Eigen::Vector3d> lbsNormals(const std::vector<float>& n, const anim::SkinWeights& w,
                                        const anim::BonePose& bones) {
  std::vector<Eigen::Vector3d> out;
  for (int v = 0; v < w.vertexCount(); ++v) {
    const Eigen::Vector3d nv(n[3 * v], n[3 * v + 1], n[3 * v + 2]);
    out.push_back((anim::blendMatrix(w, v, bones).leftCols<3>() * nv).normalized());
  }
  return out;
}
std::vector<Eigen::Vector3d> dqsNormals(const std::vector<float>& n, const anim::GpuInfluences& inf,
                                        const anim::DualQuatPose& bones) {
  std::vector<Eigen::Vector3d> out;
  for (size_t v = 0; v < n.size() / 3; ++v) {
    anim::DualQuat q[4];
    double wt[4];
    for (size_t s = 0; s < 4; ++s) {
      q[s] = bones[inf.bone[4 * v + s]];
      wt[s] = inf.weight[4 * v + s];
    }
    const anim::DualQuat b = anim::blendDualQuats(q, wt, 4);
    out.push_back(b.rotation() * Eigen::Vector3d(n[3 * v], n[3 * v + 1], n[3 * v + 2]));
  }
  return out;
}

std::vector<float> restXyz(const Eigen::Matrix3Xd& rest) {
  std::vector<float> out;
  for (int v = 0; v < rest.cols(); ++v)
    for (int i = 0; i < 3; ++i) out.push_back(static_cast<float>(rest(i, v)));
  return out;
}

struct RandomMesh {
  Eigen::Matrix3Xd rest;
  std::vector<float> normals;
  anim::SkinWeights weights;
};

// Random points and unit normals, 4 distinct random bones per vertex with random convex
// weights (some slots zero).
RandomMesh randomMesh(int vertices, int bones, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  RandomMesh m;
  m.rest.resize(3, vertices);
  m.weights.resize(vertices, bones);
  for (int v = 0; v < vertices; ++v) {
    m.rest.col(v) = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 2.0;
    Eigen::Vector3d n(u(rng), u(rng), u(rng));
    n = n.norm() > 1e-3 ? n.normalized() : Eigen::Vector3d::UnitZ();
    m.normals.insert(m.normals.end(),
                     {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())});
    std::vector<int> ids(static_cast<size_t>(bones));
    std::iota(ids.begin(), ids.end(), 0);
    std::shuffle(ids.begin(), ids.end(), rng);
    double sum = 0, w[4];
    for (int s = 0; s < 4; ++s) {
      w[s] = (s > 0 && u01(rng) < 0.25) ? 0.0 : u01(rng) + 0.01;
      sum += w[s];
    }
    for (int s = 0; s < 4; ++s) {
      m.weights.bone(s, v) = ids[static_cast<size_t>(s)];
      m.weights.weight(s, v) = w[s] / sum;
    }
  }
  return m;
}

anim::Affine34 randomRigid(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
  q.normalize();
  anim::Affine34 m;
  m.leftCols<3>() = q.toRotationMatrix();
  m.col(3) = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return m;
}

constexpr double kTol = 2e-5;  // float vs float reference, coordinates of size ~2-4

}  // namespace

using Skinning = GpuTest;

TEST_F(Skinning, LbsEqualsCpuOnRigidChain) {
  anim::ChainOptions co;
  co.model = anim::SkinModel::Lbs;
  const anim::SkinTestData d = anim::makeRigidChain(co);
  const Mesh mesh = strata::anim::toMesh(d.anim.rest, d.anim.faces);
  const std::vector<float> rest = flatten(mesh.positions), normals = flatten(mesh.normals);
  const anim::GpuInfluences inf = anim::packInfluences(d.weights);
  std::vector<std::vector<float>> frames;
  for (const auto& t : d.transforms) frames.push_back(anim::packBoneMatrices(t));
  passes::SkinningPass skin(ctx(), makeInput(passes::SkinningModel::Lbs, rest, normals, inf, co.bones, frames));
  EXPECT_EQ(skin.frameCount(), static_cast<uint32_t>(co.poses));
  for (uint32_t p : {0u, 4u, 9u}) {
    const std::vector<float> gpu = skinOnGpu(ctx(), skin, p);
    EXPECT_LT(maxPositionError(gpu, anim::skinPackedLbs(rest, inf, frames[p])), kTol) << "pose " << p;
    EXPECT_LT(maxPositionError(gpu, d.anim.poses[p]), 1e-4) << "pose " << p;  // the double animation
    EXPECT_LT(maxNormalError(gpu, lbsNormals(normals, d.weights, d.transforms[p])), 1e-5) << "pose " << p;
  }
}

TEST_F(Skinning, DqsEqualsCpuOnRigidChain) {
  anim::ChainOptions co;
  co.model = anim::SkinModel::Dqs;
  const anim::SkinTestData d = anim::makeRigidChain(co);
  const Mesh mesh = strata::anim::toMesh(d.anim.rest, d.anim.faces);
  const std::vector<float> rest = flatten(mesh.positions), normals = flatten(mesh.normals);
  const anim::GpuInfluences inf = anim::packInfluences(d.weights);
  std::vector<std::vector<float>> frames;
  std::vector<anim::DualQuatPose> dq;
  for (const auto& t : d.transforms) {
    dq.push_back(anim::toDualQuats(t));
    frames.push_back(anim::packDualQuats(dq.back()));
  }
  passes::SkinningPass skin(ctx(), makeInput(passes::SkinningModel::Dqs, rest, normals, inf, co.bones, frames));
  for (uint32_t p : {0u, 5u, 9u}) {
    const std::vector<float> gpu = skinOnGpu(ctx(), skin, p);
    EXPECT_LT(maxPositionError(gpu, anim::skinPackedDqs(rest, inf, frames[p])), kTol) << "pose " << p;
    EXPECT_LT(maxPositionError(gpu, d.anim.poses[p]), 1e-4) << "pose " << p;
    EXPECT_LT(maxNormalError(gpu, dqsNormals(normals, inf, dq[p])), 1e-5) << "pose " << p;
  }
}

TEST_F(Skinning, LbsEqualsCpuOnRandomWeights) {
  const int bones = 9;
  const RandomMesh m = randomMesh(1000, bones, 7);
  const std::vector<float> rest = restXyz(m.rest);
  const anim::GpuInfluences inf = anim::packInfluences(m.weights);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<anim::BonePose> poses(3);
  std::vector<std::vector<float>> frames;
  for (auto& pose : poses) {
    for (int b = 0; b < bones; ++b) {
      anim::Affine34 a = randomRigid(rng);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) a(r, c) += 0.2 * u(rng);  // general affine (LBS fits are affine)
      pose.push_back(a);
    }
    frames.push_back(anim::packBoneMatrices(pose));
  }
  passes::SkinningPass skin(ctx(), makeInput(passes::SkinningModel::Lbs, rest, m.normals, inf, bones, frames));
  for (uint32_t p = 0; p < 3; ++p) {
    const std::vector<float> gpu = skinOnGpu(ctx(), skin, p);
    EXPECT_LT(maxPositionError(gpu, anim::skinPackedLbs(rest, inf, frames[p])), kTol) << "pose " << p;
    EXPECT_LT(maxPositionError(gpu, anim::skinLbs(m.rest, m.weights, poses[p])), 1e-4) << "pose " << p;
    EXPECT_LT(maxNormalError(gpu, lbsNormals(m.normals, m.weights, poses[p])), 1e-4) << "pose " << p;
  }
}

TEST_F(Skinning, DqsEqualsCpuOnRandomWeightsWithAntipodalQuaternions) {
  const int bones = 9;
  const RandomMesh m = randomMesh(1000, bones, 8);
  const std::vector<float> rest = restXyz(m.rest);
  const anim::GpuInfluences inf = anim::packInfluences(m.weights);
  std::mt19937 rng(12);
  std::vector<anim::DualQuatPose> poses(3);
  std::vector<std::vector<float>> frames;
  int flipped = 0;
  for (auto& pose : poses) {
    for (int b = 0; b < bones; ++b) {
      anim::DualQuat q = anim::DualQuat::fromMatrix(randomRigid(rng));
      if (rng() % 2) {  // -q is the same transform: the blend must flip it back (antipodality)
        q.real.coeffs() = -q.real.coeffs();
        q.dual.coeffs() = -q.dual.coeffs();
        ++flipped;
      }
      pose.push_back(q);
    }
    frames.push_back(anim::packDualQuats(pose));
  }
  ASSERT_GT(flipped, 0);
  passes::SkinningPass skin(ctx(), makeInput(passes::SkinningModel::Dqs, rest, m.normals, inf, bones, frames));
  for (uint32_t p = 0; p < 3; ++p) {
    const std::vector<float> gpu = skinOnGpu(ctx(), skin, p);
    EXPECT_LT(maxPositionError(gpu, anim::skinPackedDqs(rest, inf, frames[p])), 1e-4) << "pose " << p;
    EXPECT_LT(maxNormalError(gpu, dqsNormals(m.normals, inf, poses[p])), 1e-4) << "pose " << p;
  }
}

TEST_F(Skinning, PoseToPoseInPlaceEqualsReproduce) {
  // p2p fit of a rigid chain; the GPU applies Q^t to its own previous output (eq. 4.9/4.10).
  for (anim::SkinModel model : {anim::SkinModel::Lbs, anim::SkinModel::Dqs}) {
    anim::ChainOptions co;
    co.model = model;
    const anim::SkinTestData d = anim::makeRigidChain(co);
    anim::FitOptions fo;
    fo.method = anim::FitMethod::PoseToPose;
    fo.model = model;
    const anim::SkinFit fit = anim::fitSkin(d.anim, d.weights, fo);
    const std::vector<Eigen::Matrix3Xd> cpu = anim::reproduce(fit);
    const Mesh mesh = strata::anim::toMesh(fit.rest, d.anim.faces);
    const anim::GpuInfluences inf = anim::packInfluences(fit.weights);
    std::vector<std::vector<float>> frames;
    for (const auto& t : fit.transforms)
      frames.push_back(model == anim::SkinModel::Lbs ? anim::packBoneMatrices(t)
                                                     : anim::packDualQuats(anim::toDualQuats(t)));
    passes::SkinningInput in =
        makeInput(model == anim::SkinModel::Lbs ? passes::SkinningModel::Lbs : passes::SkinningModel::Dqs,
                  flatten(mesh.positions), flatten(mesh.normals), inf, fit.boneCount(), frames);
    in.sequential = true;
    passes::SkinningPass skin(ctx(), in);
    gpu::Buffer out(ctx(), {"skinned", static_cast<VkDeviceSize>(skin.vertexCount()) * 24,
                            VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT});
    graph::Graph g;
    const auto h = skin.importInto(g);
    const auto target = g.importBuffer("skinned", {out.size()});
    skin.build(g, h, target, 0);
    gpu::GraphExecutor ex(ctx(), g);
    skin.bind(ex, h);
    ex.bind(target, out);
    for (uint32_t t = 0; t < skin.frameCount(); ++t) {
      skin.setFrame(t, fit.fromRest(static_cast<int>(t)));  // pose 0 and drift-bound anchors
      ex.run();
      const std::vector<uint8_t> bytes = out.download();
      std::vector<float> f(bytes.size() / 4);
      std::memcpy(f.data(), bytes.data(), bytes.size());
      EXPECT_LT(maxPositionError(f, cpu[t]), 1e-4) << anim::toString(model) << " pose " << t;
    }
  }
}

TEST_F(Skinning, SkinPassAloneIsNotCulled) {
  anim::ChainOptions co;
  const anim::SkinTestData d = anim::makeRigidChain(co);
  const Mesh mesh = strata::anim::toMesh(d.anim.rest, d.anim.faces);
  const anim::GpuInfluences inf = anim::packInfluences(d.weights);
  passes::SkinningPass skin(ctx(), makeInput(passes::SkinningModel::Lbs, flatten(mesh.positions), flatten(mesh.normals),
                                             inf, co.bones, {anim::packBoneMatrices(d.transforms[3])}));
  bool culled = true;
  const std::vector<float> gpu = skinOnGpu(ctx(), skin, 0, &culled);
  EXPECT_FALSE(culled);
  EXPECT_LT(maxPositionError(gpu, d.anim.poses[3]), 1e-4);  // and it ran
}

TEST_F(Skinning, SkinThenZBufferGraphChangesImageBetweenFrames) {
  anim::ChainOptions co;
  co.amplitude = 1.0;
  const anim::SkinTestData d = anim::makeRigidChain(co);
  Scene scene;
  scene.name = "chain";
  scene.source = "<test:chain>";
  scene.meshes.push_back(strata::anim::toMesh(d.anim.rest, d.anim.faces));
  scene.objects.push_back({"chain", 0, glm::mat4(1.0f), {0.9f, 0.6f, 0.3f, 1.0f}});
  scene.camera.eye = {2.0f, 0.0f, 7.0f};
  scene.camera.target = {2.0f, 0.0f, 0.0f};
  passes::SceneGpu sg(ctx(), scene, 160, 120);
  const anim::GpuInfluences inf = anim::packInfluences(d.weights);
  std::vector<float> frames;
  for (const auto& t : d.transforms) {
    const auto f = anim::packBoneMatrices(t);
    frames.insert(frames.end(), f.begin(), f.end());
  }
  passes::SkinningInput in = makeInput(passes::SkinningModel::Lbs, flatten(scene.meshes[0].positions),
                                       flatten(scene.meshes[0].normals), inf, co.bones, {frames});
  passes::SkinningPass skin(ctx(), in);
  passes::ZBufferMethod z(ctx());
  graph::Graph g;
  const auto h = sg.importInto(g);
  const auto sh = skin.importInto(g);
  skin.build(g, sh, h.vertices, sg.meshFirstVertex(0));
  const auto color = z.build(g, sg, h);
  passes::Readback rb(ctx(), g, color);
  gpu::GraphExecutor ex(ctx(), g);
  sg.bind(ex, h);
  skin.bind(ex, sh);
  rb.bind(ex);
  ex.record();
  ASSERT_FALSE(g.findPass("skin")->culled);
  ASSERT_EQ(g.passes()[g.order().front()].name, "skin");
  // The graph derived the compute-write -> vertex-input barrier before the draw.
  bool barrier = false;
  for (const graph::Barrier& b : g.findPass("zbuffer")->barriers)
    barrier |= b.resource == h.vertices.index && (b.srcAccess & VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT) &&
               (b.dstAccess & VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT);
  EXPECT_TRUE(barrier);

  skin.setFrame(0);
  ex.run();
  const ImageRGBA8 a = rb.image();
  skin.setFrame(static_cast<uint32_t>(co.poses - 1));
  ex.run();
  const ImageRGBA8 b = rb.image();
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  size_t differ = 0, covered = 0;
  const uint8_t bg = static_cast<uint8_t>(std::lround(scene.background.r * 255.0f));
  for (size_t i = 0; i < a.pixels.size(); i += 4) {
    differ += a.pixels[i] != b.pixels[i] || a.pixels[i + 1] != b.pixels[i + 1] ? 1 : 0;
    covered += std::abs(a.pixels[i] - bg) > 2 ? 1 : 0;
  }
  EXPECT_GT(covered, 200u);  // the tube is on screen
  EXPECT_GT(differ, 100u);   // and it moved between the frames
  // The vertex buffer holds the last frame's skinned pose.
  const std::vector<uint8_t> bytes = sg.vertexBuffer().download();
  std::vector<float> f(bytes.size() / 4);
  std::memcpy(f.data(), bytes.data(), bytes.size());
  EXPECT_LT(maxPositionError(f, d.anim.poses.back()), 1e-4);
}

TEST_F(Skinning, RejectsBadInput) {
  passes::SkinningInput in;
  in.restPositions = {0, 0, 0};
  in.restNormals = {0, 0, 1};
  in.bones = {0, 0, 0, 3};
  in.weights = {1, 0, 0, 0};
  in.boneCount = 2;
  in.frames.assign(24, 0.0f);
  EXPECT_THROW({ passes::SkinningPass bad(ctx(), in); }, Error);  // bone 3 of 2
  in.bones = {0, 0, 0, 1};
  in.frames.assign(23, 0.0f);
  EXPECT_THROW({ passes::SkinningPass bad(ctx(), in); }, Error);  // not a whole frame
}
