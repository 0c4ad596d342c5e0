// Issue 18, defect 9: one input rule for every strata-anim command (loadAnimation): a
// folder of OBJ frames or a .gltf/.glb file.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "anim/bones.h"
#include "anim/gltf_animation.h"
#include "anim/mesh_animation.h"
#include "anim/skin_testdata.h"
#include "core/error.h"

namespace fs = std::filesystem;
using namespace strata::anim;

#include "anim_input_fixture.h"

using namespace strata::testing::anim_input;

// Defect 9: every command accepts the same inputs (a folder of OBJ frames or a glTF file).
TEST(AnimInputRule, OneInputRuleForFoldersAndGltf) {
  const fs::path d = seqDir("rule") / "seq";
  fs::create_directories(d);
  std::ofstream(d / "1.obj") << kQuad;
  std::ofstream(d / "2.obj") << kQuad;
  EXPECT_EQ(loadAnimation(d.string()).poseCount(), 2);
  EXPECT_EQ(loadAnimation(writeGltf("rule.GLTF", animGltf(channel(kTarget, kSampler)))).vertexCount(), 3);
  EXPECT_HAS(refusal([&] { loadAnimation((d / "1.obj").string()); }),
             "not a folder of OBJ frames or a .gltf/.glb file");
  EXPECT_HAS(refusal([&] { loadAnimation("/nonexistent/seq"); }),
             "/nonexistent/seq: not a folder of OBJ frames or a .gltf/.glb file");
}
