// Issue 18, defects 9 and 11: animation inputs that were accepted as nonsense, quietly
// reinterpreted, or failed with an internal message. Each is refused by name (InputError
// naming the file and the problem) or, for the motionless case, fitted.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "anim/bones.h"
#include "anim/gltf_animation.h"
#include "anim/mesh_animation.h"
#include "anim/mesh_graph.h"
#include "anim/segmentation.h"
#include "anim/skin_testdata.h"
#include "core/error.h"

namespace fs = std::filesystem;
using namespace strata::anim;

#include "anim_input_fixture.h"

using namespace strata::testing::anim_input;

TEST(BadAnimInput, TheGltfFixtureLoads) {
  const MeshAnimation a = loadGltfAnimation(writeGltf("ok.gltf", animGltf(channel(kTarget, kSampler))));
  EXPECT_EQ(a.vertexCount(), 3);
  EXPECT_GT(a.poseCount(), 1);
}

// Defect 11: invalid glTF was quietly reinterpreted with exit 0.
TEST(BadAnimInput, InvalidGltfAnimationIsRefusedByName) {
  const auto load = [](const std::string& name, const std::string& text) {
    return refusal([&] { loadGltfAnimation(writeGltf(name, text)); });
  };
  EXPECT_HAS(load("nonode.gltf", animGltf(channel(R"({"node": 7, "path": "translation"})", kSampler))),
             "nonode.gltf: animation 0 channel 0 targets node 7, which does not exist");
  EXPECT_HAS(load("skin.gltf", animGltf(channel(kTarget, kSampler), R"(, "skin": 3)")),
             "skin.gltf: node 0 refers to skin 3, which does not exist");
  EXPECT_HAS(load("vec3.gltf", animGltf(channel(kTarget, R"({"input": 2, "output": 2})"))),
             "vec3.gltf: animation 0 channel 0: sampler 0 input (accessor 2) must be SCALAR key times");
  EXPECT_HAS(load("interp.gltf", animGltf(channel(kTarget, R"({"input": 1, "output": 2, "interpolation": "BOUNCY"})"))),
             "interp.gltf: animation 0 channel 0: sampler 0 has an unknown interpolation 'BOUNCY'");
  std::string neg = animGltf(channel(kTarget, kSampler));
  neg.replace(neg.find("\"byteOffset\": 36"), 16, "\"byteOffset\": -4");
  EXPECT_HAS(load("negoffset.gltf", neg),
             "negoffset.gltf: invalid glTF: $.bufferViews[1].byteOffset must be a non-negative");
}

// Defect 11: a key time of 1e30 overflowed static_cast<int> (undefined) and said "no poses".
TEST(BadAnimInput, HugeKeyTimeIsNamed) {
  // Key times (0, 1e30) as floats.
  std::string text = animGltf(channel(kTarget, kSampler));
  const std::string b64 =
      "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAMrySXEAAAAAAAAAAAAAAAAAAIA/AAAAAAAAAAA=";
  const std::size_t at = text.find("base64,") + 7;
  text.replace(at, text.find('"', at) - at, b64);
  EXPECT_HAS(refusal([&] { loadGltfAnimation(writeGltf("time.gltf", text)); }),
             "time.gltf: animation 0 channel 0: a key time");
}

// Defect 9: a coordinate of 1e30 was fitted "successfully" with an absurd E_RMS.
TEST(BadAnimInput, FarOutlierIsRefusedWithFileLineAndVertex) {
  const fs::path d = seqDir("outlier") / "seq";
  fs::create_directories(d);
  std::ofstream(d / "1.obj") << kQuad;
  std::ofstream(d / "2.obj") << "# frame 2\nv 0 0 0\nv 1 0 0\nv 1e30 1 0\nv 1 1 0.5\nv 0.5 0.5 0.2\n"
                                "f 1 2 5\nf 2 4 5\nf 4 3 5\nf 3 1 5\n";
  const std::string e = refusal([&] { loadObjSequence(d.string()); });
  EXPECT_HAS(e, (d / "2.obj").string() + ":4: vertex 3");
  EXPECT_HAS(e, "lies absurdly far from the rest of the mesh");
}

// Defect 11: 7.OBJ (upper case) was skipped silently.
TEST(BadAnimInput, UpperCaseObjFramesAreFrames) {
  const fs::path d = seqDir("upper") / "seq";
  fs::create_directories(d);
  for (const char* name : {"1.obj", "2.OBJ", "3.Obj"}) std::ofstream(d / name) << kQuad;
  EXPECT_EQ(listObjFrames(d.string()).size(), 3u);
  EXPECT_EQ(loadObjSequence(d.string()).poseCount(), 3);
}

// Defect 11: a motionless animation made trajectory clustering return ids with gaps and the
// fit fail with the internal "segment ids must be 0..S-1 ... 2 is missing".
TEST(BadAnimInput, MotionlessAnimationClustersWithoutGaps) {
  MeshAnimation a = makeDeformableTube(4);
  for (auto& p : a.poses) p = a.rest;  // no motion at all
  ClusterOptions co;
  co.bones = 10;
  const std::vector<int> seg = clusterByTrajectories(a, co);
  const int count = *std::max_element(seg.begin(), seg.end()) + 1;
  std::vector<int> used(static_cast<std::size_t>(count), 0);
  for (int s : seg) used[static_cast<std::size_t>(s)] = 1;
  for (int s = 0; s < count; ++s) EXPECT_TRUE(used[static_cast<std::size_t>(s)]) << "segment id " << s << " unused";
  EXPECT_NO_THROW(weightsFromSegments(a, seg));
}

// Defect 11: the default rotation feature split a motionless animation into 10 segments
// (rounding noise of the angle, ~1e-8 rad, clustered as motion) while velocity and
// acceleration gave 1. No motion is one segment per connected component, for every feature.
TEST(BadAnimInput, MotionlessAnimationIsOneSegmentForEveryFeature) {
  MeshAnimation a = makeDeformableTube(6);
  // Off-axis, scaled and moved, so the coordinates are not round numbers: a frame inverse
  // times the same frame is the identity only up to rounding, as in real meshes.
  const Eigen::Matrix3d M = 1.37 * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  a.rest = (M * a.rest).colwise() + Eigen::Vector3d(0.31, -2.7, 11.3);
  for (auto& p : a.poses) p = a.rest;
  const MeshGraph g = buildMeshGraph(a);
  for (FeatureKind kind : {FeatureKind::RotationAngle, FeatureKind::Velocity, FeatureKind::Acceleration}) {
    SegmentationOptions o;
    o.feature.kind = kind;
    o.baseline = false;
    const SegmentationResult r = segmentAnimation(a, g, o);
    for (const Partition& p : r.posePartitions)
      EXPECT_EQ(*std::max_element(p.begin(), p.end()), 0) << featureName(kind) << ": a pose partition of no motion";
    for (const Resolution& res : r.resolutions)
      EXPECT_EQ(*std::max_element(res.segments.begin(), res.segments.end()), 0) << featureName(kind) << " h " << res.h;
  }
}
