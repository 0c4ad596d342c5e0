// The deformation tool's CPU side (thesis 8.2; engine/anim/deform_tool.h): the stroke
// script refuses bad input by file and stroke, the geodesic distances of the mesh graph,
// the falloff that is exactly zero beyond the radius, smoothing that keeps the vertex count
// and the connectivity, and the animation it produces.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "anim/deform_tool.h"
#include "core/error.h"
#include "scene/generators.h"

using namespace strata;
using namespace strata::anim;

namespace {

Mesh sphere() {
  return makeDeformedSphere(32, 16, [](const glm::vec3& p) { return p; });
}

std::string refusal(const std::string& json, const Mesh& m) {
  try {
    parseStrokeScript(json, "strokes.json", m);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST(DeformTool, BadStrokesAreRefusedByFileAndStroke) {
  const Mesh m = sphere();
  const std::string nv = std::to_string(m.positions.size());
  EXPECT_NE(refusal(R"({"strokes":[{"vertex":)" + nv + R"(,"displacement":[0,1,0],"radius":0.5,"frames":[1,2]}]})", m)
                .find("strokes.json: strokes[0].vertex: " + nv + " is not a vertex of the mesh"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"strokes":[{"vertex":1,"displacement":[0,"nan",0],"radius":0.5,"frames":[1,2]}]})", m)
                .find("strokes.json: strokes[0].displacement: not a finite number ('nan')"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"strokes":[{"vertex":1,"displacement":[0,NaN,0],"radius":0.5,"frames":[1,2]}]})", m)
                .find("strokes.json: malformed JSON"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"strokes":[{"vertex":1,"displacement":[0,1,0],"radius":0,"frames":[1,2]}]})", m)
                .find("strokes.json: strokes[0].radius: must be > 0"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"strokes":[{"vertex":1,"displacement":[0,1,0],"radius":1,"frames":[3,2]}]})", m)
                .find("strokes.json: strokes[0].frames"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"strokes":[]})", m).find("strokes.json: \"strokes\""), std::string::npos);
  EXPECT_NE(refusal(R"({"strokes":[{"displacement":[0,1,0],"radius":1,"frames":[1,2]}]})", m)
                .find("needs \"vertex\" or \"point\""),
            std::string::npos);
  // A reference frame with another connectivity.
  Mesh other = m;
  std::swap(other.indices[0], other.indices[1]);
  try {
    requireSameConnectivity(m, other, "frames/7.obj");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frames/7.obj: the reference frame's triangles differ"), std::string::npos);
  }
  other = m;
  other.positions.pop_back();
  EXPECT_THROW(requireSameConnectivity(m, other, "x"), InputError);
  EXPECT_THROW(loadStrokeScript("/nonexistent/strokes.json", m), InputError);
}

TEST(DeformTool, GeodesicDistancesFollowTheSurface) {
  const Mesh m = sphere();
  // Vertex 0 is a pole: the great-circle distance to a vertex is acos(p . pole).
  const std::vector<double> g = geodesicDistances(m, 0);
  const glm::vec3 pole = m.positions[0];
  double worst = 0.0;
  for (size_t v = 0; v < g.size(); ++v) {
    const double arc = std::acos(std::clamp(double(glm::dot(m.positions[v], pole)), -1.0, 1.0));
    EXPECT_GE(g[v] + 1e-6, double(glm::length(m.positions[v] - pole))) << v;  // never below the straight line
    worst = std::max(worst, std::abs(g[v] - arc));
  }
  EXPECT_LT(worst, 0.25);  // edge paths stay close to the great circle on a 32 x 16 sphere
  EXPECT_EQ(warpFalloff(0.5, 0.5), 0.0);
  EXPECT_EQ(warpFalloff(0.0, 0.5), 1.0);
}

TEST(DeformTool, FalloffIsZeroBeyondTheRadiusAndSmoothingKeepsTheMesh) {
  const Mesh m = sphere();
  const StrokeScript s = parseStrokeScript(
      R"({"strokes":[{"vertex":0,"displacement":[0,-1.2,0],"radius":0.8,"frames":[1,4],"smooth":2},
                     {"point":[0,-1,0],"displacement":[0.3,0,0],"radius":0.5,"frames":[3,5]}]})",
      "s.json", m);
  EXPECT_EQ(s.frames, 6);
  EXPECT_EQ(s.referenceFrames, (std::vector<int>{0, 2}));
  const auto fields = strokeFields(m, s);
  const auto frames = evaluateStrokes(m, s, fields);
  ASSERT_EQ(frames.size(), 6u);
  size_t moved = 0, kept = 0;
  for (size_t v = 0; v < m.positions.size(); ++v) {
    bool inside = false;
    for (size_t k = 0; k < s.strokes.size(); ++k) {
      if (fields[k].distance[v] >= s.strokes[k].radius) EXPECT_EQ(fields[k].weight[v], 0.0f);
      inside = inside || fields[k].distance[v] < s.strokes[k].radius;
    }
    const bool same = frames.back()[3 * v] == frames[0][3 * v] && frames.back()[3 * v + 1] == frames[0][3 * v + 1] &&
                      frames.back()[3 * v + 2] == frames[0][3 * v + 2];
    if (!inside) {
      EXPECT_TRUE(same) << "vertex " << v << " beyond every radius moved";
      ++kept;
    } else if (!same) {
      ++moved;
    }
  }
  EXPECT_GT(moved, 20u);
  EXPECT_GT(kept, m.positions.size() / 2);  // most of the sphere is beyond both radii
  // The pulled vertex moves by the whole displacement before smoothing: at least most of it.
  EXPECT_LT(frames[4][1], m.positions[0].y - 0.8f);
  const MeshAnimation a = strokeAnimation(m, frames, "pushed");
  EXPECT_EQ(a.vertexCount(), static_cast<int>(m.positions.size()));
  EXPECT_EQ(a.poseCount(), 5);
  for (size_t t = 0; t < m.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(a.faces(k, static_cast<Eigen::Index>(t)), static_cast<int>(m.indices[3 * t + k]));
  validateAnimation(a, "pushed");
  // Written as an OBJ sequence and read back by the loader the other modules use.
  const std::string dir = (std::filesystem::temp_directory_path() / "strata_deform_test" / "pushed").string();
  std::filesystem::remove_all(std::filesystem::path(dir).parent_path());
  writeObjSequence(a, dir);
  const MeshAnimation b = loadObjSequence(dir);
  EXPECT_EQ(b.poseCount(), 5);
  EXPECT_EQ(b.faces, a.faces);
  EXPECT_LT((b.poses[3] - a.poses[3]).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(DeformTool, WeightedNormalsOfASpherePointOutwards) {
  const Mesh m = sphere();
  std::vector<float> p;
  for (const auto& q : m.positions) p.insert(p.end(), {q.x, q.y, q.z});
  const auto n = weightedNormals(p, m.indices);
  for (size_t v = 0; v < m.positions.size(); ++v)
    EXPECT_GT(glm::dot(glm::vec3(n[3 * v], n[3 * v + 1], n[3 * v + 2]), m.positions[v]), 0.98f);
}
