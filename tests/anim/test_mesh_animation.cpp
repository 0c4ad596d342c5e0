#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "anim/mesh_animation.h"
#include "core/error.h"

namespace fs = std::filesystem;
using namespace strata::anim;

namespace {
fs::path makeSeq(const std::string& name) {
  fs::path root = fs::temp_directory_path() / ("strata_seq_" + name);
  fs::remove_all(root);
  fs::create_directories(root / name);
  return root;
}
void write(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }
const char* kTri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
}  // namespace

TEST(MeshAnimation, NaturalFrameOrderAndRestPose) {
  fs::path root = makeSeq("seq");
  write(root / "seq.obj", kTri);
  write(root / "seq" / "10.obj", "v 0 0 10\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  write(root / "seq" / "2.obj", "v 0 0 2\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  write(root / "seq" / "1.obj", "v 0 0 1\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  MeshAnimation a = loadObjSequence((root / "seq").string());
  ASSERT_EQ(a.poseCount(), 3);
  EXPECT_EQ(a.poses[0](2, 0), 1.0);
  EXPECT_EQ(a.poses[1](2, 0), 2.0);
  EXPECT_EQ(a.poses[2](2, 0), 10.0);
  EXPECT_EQ(a.rest(2, 0), 0.0);
  EXPECT_EQ(a.faceCount(), 1);
}

TEST(MeshAnimation, RejectsVertexCountMismatchNamingTheFrame) {
  fs::path root = makeSeq("bad");
  write(root / "bad.obj", kTri);
  write(root / "bad" / "1.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\n");
  try {
    loadObjSequence((root / "bad").string());
    FAIL();
  } catch (const strata::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("1.obj"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("4 vertices"), std::string::npos);
  }
}

TEST(MeshAnimation, RejectsEmptySequence) {
  fs::path root = makeSeq("empty");
  EXPECT_THROW(loadObjSequence((root / "empty").string()), strata::InputError);
}

TEST(DataMeshAnimation, LoadsHorseGallop) {
  const fs::path dir = fs::path(STRATA_TEST_DATA_DIR) / "anim" / "horse-gallop";
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data absent: " << dir;
  MeshAnimation a = loadObjSequence(dir.string());
  EXPECT_EQ(a.poseCount(), 48);
  EXPECT_EQ(a.vertexCount(), 8431);
}
