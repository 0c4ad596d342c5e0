// The JSON and PLY outputs of a segmentation read back as written.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "anim/procedural.h"
#include "anim/segmentation_io.h"
#include "core/error.h"

namespace fs = std::filesystem;
using namespace strata::anim;

TEST(SegIo, JsonAndPlyRoundTrip) {
  const ProceduralAnimation c = makeCylinderChain(3);
  const MeshGraph g = buildMeshGraph(c.anim);
  SegmentationOptions o;
  o.partition.clusters = 3;
  o.h = {0.0, 0.2};
  const SegmentationResult r = segmentAnimation(c.anim, g, o);
  const fs::path dir = fs::temp_directory_path() / "strata_seg_io";
  fs::create_directories(dir);
  SegmentationJsonInfo info;
  info.clusters = 3;
  info.method = "hierarchical";
  info.feature = "rotation";
  info.withPoses = true;
  writeSegmentationJson((dir / "s.json").string(), c.anim, r, info);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "s.json"));
  EXPECT_EQ(j["vertices"], c.anim.vertexCount());
  ASSERT_EQ(j["resolutions"].size(), 2u);
  const auto seg = j["resolutions"][1]["vertex_segment"].get<std::vector<int>>();
  EXPECT_EQ(seg, r.resolutions[1].segments);
  EXPECT_EQ(j["resolutions"][1]["segment_colour"].size(), static_cast<std::size_t>(labelCount(seg)));
  EXPECT_EQ(j["pose_partitions"].size(), static_cast<std::size_t>(c.anim.poseCount()));
  EXPECT_GE(j["timings_s"]["total_offline"].get<double>(), 0.0);

  writeColouredPly((dir / "f.ply").string(), c.anim.poses[0], c.anim.faces, r.resolutions[1].segments,
                   r.resolutions[1].colours);
  std::ifstream ply(dir / "f.ply");
  std::string line;
  int vertices = -1, faces = -1;
  while (std::getline(ply, line) && line != "end_header") {
    std::istringstream ss(line);
    std::string a, b;
    int n = 0;
    ss >> a >> b >> n;
    if (a == "element" && b == "vertex") vertices = n;
    if (a == "element" && b == "face") faces = n;
  }
  EXPECT_EQ(vertices, c.anim.vertexCount());
  EXPECT_EQ(faces, c.anim.faceCount());
  float x, y, z;
  int red, green, blue;
  ply >> x >> y >> z >> red >> green >> blue;
  const Rgb col = r.resolutions[1].colours.colour[static_cast<std::size_t>(r.resolutions[1].segments[0])];
  EXPECT_EQ(red, static_cast<int>(std::lround(col.r * 255)));
  EXPECT_NEAR(x, c.anim.poses[0](0, 0), 1e-5);

  EXPECT_THROW(writeColouredPly((dir / "g.ply").string(), c.anim.poses[0], c.anim.faces, Partition(3, 0),
                                r.resolutions[1].colours),
               strata::InputError);
  // A missing folder is created; a path below a regular file cannot be written.
  EXPECT_NO_THROW(writeSegmentationJson((dir / "new" / "folder" / "seg.json").string(), c.anim, r, info));
  std::ofstream(dir / "plain.txt") << "not a folder";
  EXPECT_THROW(writeSegmentationJson((dir / "plain.txt" / "seg.json").string(), c.anim, r, info), strata::InputError);
}
