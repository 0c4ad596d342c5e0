// Trim rendering with dynamic rules (thesis 8.1.1, 8.1.2, Alg. 8.11-8.13) through the trimdyn
// resolve of every exact capture, validation on: over every frame of a deformation sequence
// made with the deformation tool (a sphere whose top is pushed down through its bottom, then
// a side pushed in), each rule's pick buffer equals the CPU reference's (passes/trim/
// dyn_reference) on every pixel, with the reference frame switched mid-sequence; the first
// frame equals the static alternating border rule; the answer does not depend on the draw
// or triangle order; the deformation tool's GPU passes match its CPU evaluation.
#include <algorithm>
#include <cstdio>
#include <numeric>
#include <random>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "anim/deform_tool.h"
#include "common/fragment_capture.h"
#include "deform/deform_input.h"
#include "deform/deform_pass.h"
#include "gpu/graph_executor.h"
#include "gpu_test.h"
#include "reference/reference.h"
#include "scene/generators.h"
#include "trim/dyn_reference.h"
#include "trim/dyn_run.h"
#include "trim/trim_reference.h"

using namespace strata;
using strata::testing::GpuTest;

namespace {

constexpr uint32_t kW = 96, kH = 72;

Mesh baseSphere() {
  return makeDeformedSphere(24, 12, [](const glm::vec3& p) { return p; });
}

Scene baseScene() {
  Scene s;
  s.name = "dynsphere";
  s.source = "<test:dynsphere>";
  s.camera.eye = {2.4f, 1.2f, 3.4f};
  s.camera.target = {0.0f, -0.3f, 0.0f};
  SceneObject o;
  o.color = {0.7f, 0.8f, 0.9f, 1.0f};
  s.objects = {o};
  return s;
}

// The sequence: the top pulled down through the bottom (frames 1-4), then a side pushed in
// (5-7); reference frames 0 and 4.
struct Sequence {
  Mesh mesh;
  anim::StrokeScript script;
  std::vector<anim::StrokeField> fields;
  std::vector<std::vector<float>> frames;  // positions
};
Sequence sequence(const char* second = R"({"point":[1,0,0],"displacement":[-1.5,0,0],"radius":0.6,"frames":[5,7]})") {
  Sequence q;
  q.mesh = baseSphere();
  q.script = anim::parseStrokeScript(
      std::string(R"({"strokes":[{"vertex":0,"displacement":[0,-2.5,0],"radius":0.9,"frames":[1,4],"smooth":1},)") +
          second + "]}",
      "<test strokes>", q.mesh);
  q.fields = anim::strokeFields(q.mesh, q.script);
  q.frames = anim::evaluateStrokes(q.mesh, q.script, q.fields);
  return q;
}

std::vector<float> positionNormal(const std::vector<float>& p, const std::vector<uint32_t>& indices) {
  const std::vector<float> n = anim::weightedNormals(p, indices);
  std::vector<float> out;
  for (size_t v = 0; v < p.size() / 3; ++v)
    out.insert(out.end(), {p[3 * v], p[3 * v + 1], p[3 * v + 2], n[3 * v], n[3 * v + 1], n[3 * v + 2]});
  return out;
}
std::vector<glm::vec3> vec3s(const std::vector<float>& p) {
  std::vector<glm::vec3> v(p.size() / 3);
  for (size_t i = 0; i < v.size(); ++i) v[i] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
  return v;
}

passes::DynFrameKind kindOf(const anim::StrokeScript& s, int t) {
  if (t == 0) return passes::DynFrameKind::First;
  return std::binary_search(s.referenceFrames.begin(), s.referenceFrames.end(), t) ? passes::DynFrameKind::Reference
                                                                                   : passes::DynFrameKind::Follow;
}

passes::MethodParams params() {
  passes::MethodParams p;
  p.slots = 24;
  p.poolPerPixel = 16;
  p.k = 48;
  return p;
}

// Runs the whole sequence on `method`; per frame the GPU picks mapped to (object 0's
// triangle in the unshuffled mesh) + flags, after checking them against the CPU reference.
struct SeqRun {
  std::vector<std::vector<std::array<uint32_t, 2>>> picks;  // pick as original triangle + 1
  uint64_t shown = 0, violations = 0;
  std::vector<uint64_t> violationsPerFrame;
  // Per frame: fragments the capture stored (ab_linked's node counter), the exact reference's
  // fragments of the two-object scene as uploaded, and of those the reference copies of
  // unmoved triangles (object 1, frame.class 2).
  std::vector<uint64_t> stored, referenceTotal, unmovedCopies;
  std::vector<uint32_t> iterations;  // peeling: the loop's iterations that peeled, per frame
  uint64_t unresolved = 0;           // peeling with a bound: pixels flagged kTrimFlagUnresolved
};
SeqRun runSequence(gpu::Context& ctx, const Sequence& q, const std::string& method, DynamicRule rule,
                   bool shuffle = false, const ClipPlane* clip = nullptr, int frames = -1, uint32_t maxPasses = 0,
                   bool cull = true) {
  Mesh mesh = q.mesh;
  std::vector<uint32_t> perm(mesh.triangleCount());
  std::iota(perm.begin(), perm.end(), 0u);
  if (shuffle) {
    std::mt19937 rng(99);
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<uint32_t> idx;
    for (uint32_t t : perm)
      idx.insert(idx.end(), {q.mesh.indices[3 * t], q.mesh.indices[3 * t + 1], q.mesh.indices[3 * t + 2]});
    mesh.indices = idx;
  }
  const Scene s = passes::dynTrimScene(mesh, baseScene());
  const std::vector<uint32_t> order = shuffle ? std::vector<uint32_t>{1, 0} : std::vector<uint32_t>{};
  passes::SceneGpu sg(ctx, s, kW, kH, order);
  passes::DynTrimSetup setup = passes::dynTrimSetupFor(s, sg, rule, order, clip);
  setup.cullUnmoved = cull;
  passes::DynTrimState state(ctx, sg, mesh, setup);
  passes::DynTrimReference cpu(kW, kH, setup);
  passes::MethodParams mp = params();
  if (maxPasses) mp.maxPasses = maxPasses;
  passes::DynTrimRunner runner(ctx, sg, state, method, mp);
  std::vector<glm::vec3> refPos = vec3s(q.frames[0]);
  SeqRun out;
  for (int t = 0; t < (frames < 0 ? q.script.frames : frames); ++t) {
    SCOPED_TRACE(method + std::string(" ") + dynamicRuleName(rule) + " frame " + std::to_string(t) +
                 (shuffle ? " shuffled" : ""));
    sg.updateMeshVertices(0, positionNormal(q.frames[t], mesh.indices));
    const passes::DynFrameKind kind = kindOf(q.script, t);
    state.setFrame(kind);
    const passes::ReferenceFrame ref = passes::captureReference(ctx, sg);
    const std::vector<glm::vec3> cur = vec3s(q.frames[t]);
    const std::vector<bool> moved = passes::movedTriangles(cur, refPos, mesh.indices);
    const auto want = cpu.frame(ref, moved, kind);
    uint64_t unmovedCopies = 0;
    for (const passes::FragmentWords& f : ref.fragments) {
      const uint32_t tri = f[2] - 1 - setup.primitiveBase[1];
      unmovedCopies += (f[3] >> 8) == 1 && tri < moved.size() && !moved[tri] ? 1 : 0;
    }
    out.referenceTotal.push_back(ref.total());
    out.unmovedCopies.push_back(unmovedCopies);
    if (t > 0) runner.rebuild();  // exact A-buffers size their pool for this frame
    const passes::DynFrameResult r = runner.run();
    EXPECT_EQ(r.stats.geometryOverflow, 0u);
    out.stored.push_back(r.stats.nodeCounter);
    out.iterations.push_back(r.stats.iterationsPeeled);
    if (maxPasses) {
      // Bounded peeling: a pixel still walking at the bound is flagged unresolved (pick none,
      // counted as left at the bound), every other pixel equals the CPU reference.
      uint64_t unresolved = 0, wrong = 0;
      for (size_t p = 0; p < r.picks.size(); ++p) {
        const auto [pick, flags] = r.picks[p];
        if (flags & kTrimFlagUnresolved) {
          ++unresolved;
          wrong += pick != kTrimPickNone || (flags & ~kTrimFlagUnresolved) != want[p].flags ? 1 : 0;
        } else {
          wrong += pick != want[p].pick || flags != want[p].flags ? 1 : 0;
        }
      }
      EXPECT_EQ(wrong, 0u);
      EXPECT_EQ(unresolved, r.stats.pixelsLeftAtBound);
      out.unresolved += unresolved;
    } else {
      const passes::DynCompare c = passes::compareDynTrim(r.picks, want);
      EXPECT_EQ(c.wrong, 0u);
      EXPECT_EQ(c.flagged, 0u);
      EXPECT_EQ(c.exact, c.pixels);
    }
    const passes::DynCompare c = passes::compareDynTrim(r.picks, want);
    out.shown += c.shown;
    out.violations += c.violations;
    out.violationsPerFrame.push_back(c.violations);
    std::vector<std::array<uint32_t, 2>> mapped(r.picks.size());
    for (size_t p = 0; p < r.picks.size(); ++p) {
      uint32_t pick = r.picks[p][0];
      if (pick != kTrimPickNone && pick != kTrimPickCap) pick = perm.at(pick - 1 - setup.primitiveBase[0]) + 1;
      mapped[p] = {pick, r.picks[p][1]};
    }
    out.picks.push_back(mapped);
    if (kind != passes::DynFrameKind::Follow) refPos = cur;
  }
  // The GPU kept S_r as the host did: S_r's vertices are the last reference frame's.
  const auto bytes = sg.vertexBuffer().download();
  std::vector<float> words(bytes.size() / 4);
  std::memcpy(words.data(), bytes.data(), words.size() * 4);
  const uint32_t rf = sg.meshFirstVertex(1);
  for (size_t v = 0; v < refPos.size(); ++v)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(words[6 * (rf + v) + k], refPos[v][k]) << "S_r vertex " << v;
  return out;
}

}  // namespace

using TrimDynamic = GpuTest;

// Every exact capture, the confluent rule (one test per capture: ctest runs them in parallel).
#define DYN_EXACT_TEST(NAME, METHOD)                                        \
  TEST_F(TrimDynamic, NAME) {                                               \
    const Sequence q = sequence();                                          \
    const SeqRun r = runSequence(ctx(), q, METHOD, DynamicRule::Confluent); \
    EXPECT_GT(r.shown, 2000u);                                              \
  }
DYN_EXACT_TEST(ConfluentAbFixed, "ab_fixed")
DYN_EXACT_TEST(ConfluentAbLinked, "ab_linked")
DYN_EXACT_TEST(ConfluentAbPrefix, "ab_prefix")
DYN_EXACT_TEST(ConfluentSbuffer, "sbuffer")
DYN_EXACT_TEST(ConfluentKplusArray, "kplus_array")
DYN_EXACT_TEST(ConfluentKplusSb, "kplus_sb")
DYN_EXACT_TEST(ConfluentKbAbLinked, "kb_ab_linked")

TEST_F(TrimDynamic, UnmovedTrianglesAreCapturedOnce) {
  // Culling S_r's copies of the frame.class-2 triangles (thesis 8.1.2: a primitive in both
  // frames is drawn once): the capture stores exactly the exact reference's fragments less
  // those copies, on every frame (so the scene's index buffer was restored between runs: the
  // reference, drawn from it, still sees both copies), and shows the same picks as without
  // the culling, both equal to the CPU reference (runSequence checks every pixel).
  const Sequence q = sequence();
  const SeqRun culled = runSequence(ctx(), q, "ab_linked", DynamicRule::Confluent, false, nullptr, -1, 0, true);
  const SeqRun both = runSequence(ctx(), q, "ab_linked", DynamicRule::Confluent, false, nullptr, -1, 0, false);
  ASSERT_EQ(culled.stored.size(), static_cast<size_t>(q.script.frames));
  ASSERT_EQ(both.stored.size(), culled.stored.size());
  uint64_t dropped = 0;
  for (size_t t = 0; t < culled.stored.size(); ++t) {
    SCOPED_TRACE("frame " + std::to_string(t));
    EXPECT_EQ(both.referenceTotal[t], culled.referenceTotal[t]);
    EXPECT_EQ(both.stored[t], both.referenceTotal[t]);
    EXPECT_EQ(culled.stored[t], culled.referenceTotal[t] - culled.unmovedCopies[t]);
    EXPECT_EQ(both.stored[t] - culled.stored[t], culled.unmovedCopies[t]);
    EXPECT_TRUE(culled.picks[t] == both.picks[t]);
    dropped += culled.unmovedCopies[t];
  }
  // Not trivial: frame 0 (S_r = S_t) loses the whole reference copy, later frames a part.
  EXPECT_EQ(culled.unmovedCopies[0] * 2, culled.referenceTotal[0]);
  EXPECT_GT(culled.unmovedCopies[3], 0u);
  EXPECT_LT(culled.unmovedCopies[3] * 2, culled.referenceTotal[3]);
  EXPECT_GT(dropped, 10000u);
}

TEST_F(TrimDynamic, EveryRuleEqualsTheCpuReference) {
  const Sequence q = sequence();
  for (DynamicRule rule : {DynamicRule::ConstructiveOr, DynamicRule::ConstructiveAnd, DynamicRule::ConstructiveAndNot,
                           DynamicRule::Homogeneous})
    runSequence(ctx(), q, "ab_linked", rule);
}

TEST_F(TrimDynamic, ClippedAndCappedEqualsTheCpuReference) {
  const Sequence q = sequence();
  const ClipPlane near{{0.0f, 0.0f, 0.2f}, {0.3f, 0.2f, 1.0f}, true};
  runSequence(ctx(), q, "ab_prefix", DynamicRule::Confluent, false, &near);
  const ClipPlane far{{0.0f, 0.0f, -0.1f}, {0.0f, 0.0f, -1.0f}, true};
  runSequence(ctx(), q, "ab_linked", DynamicRule::ConstructiveOr, false, &far);
}

TEST_F(TrimDynamic, IndependentOfDrawAndTriangleOrder) {
  const Sequence q = sequence();
  const SeqRun a = runSequence(ctx(), q, "ab_linked", DynamicRule::Confluent);
  const SeqRun b = runSequence(ctx(), q, "ab_linked", DynamicRule::Confluent, true);
  ASSERT_EQ(a.picks.size(), b.picks.size());
  for (size_t t = 0; t < a.picks.size(); ++t) EXPECT_TRUE(a.picks[t] == b.picks[t]) << "frame " << t;
}

TEST_F(TrimDynamic, FirstFrameIsTheStaticBorderRule) {
  // S_0 alone through the static trim reference (alternating border) shows what the dynamic
  // rules show on the first frame (object 0's primitive ids are the same in both scenes).
  const Sequence q = sequence();
  Scene single = baseScene();
  single.meshes = {q.mesh};
  single.rule = TrimRule::Border;
  passes::SceneGpu one(ctx(), single, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), one);
  const passes::TrimReference stat = passes::trimReferenceOf(
      ref, passes::trimSetupFor(single, one, TrimMode::Trim, TrimRule::Border), one.background());
  for (DynamicRule rule : {DynamicRule::ConstructiveOr, DynamicRule::Confluent, DynamicRule::Homogeneous}) {
    const SeqRun r = runSequence(ctx(), q, "ab_linked", rule, false, nullptr, 1);
    size_t same = 0;
    for (size_t p = 0; p < stat.pixels.size(); ++p) same += r.picks[0][p][0] == stat.pixels[p].pick ? 1 : 0;
    EXPECT_EQ(same, stat.pixels.size()) << dynamicRuleName(rule);
  }
}

TEST_F(TrimDynamic, HomogeneousRuleReportsMovingTheTrimmedOffCap) {
  // Frames 1-4 push the top through the bottom: the part below the bottom is trimmed off
  // (exterior on both sides). Frames 5-7 (reference frame 4) move that part sideways, which
  // the homogeneous confluent rule forbids: reported on the GPU as on the CPU, and only there.
  const Sequence q = sequence(R"({"vertex":0,"displacement":[0.6,0,0],"radius":0.5,"frames":[5,7]})");
  const SeqRun r = runSequence(ctx(), q, "ab_linked", DynamicRule::Homogeneous);
  ASSERT_EQ(r.violationsPerFrame.size(), 8u);
  for (int t = 0; t <= 4; ++t) EXPECT_EQ(r.violationsPerFrame[static_cast<size_t>(t)], 0u) << "frame " << t;
  uint64_t later = 0;
  for (int t = 5; t <= 7; ++t) later += r.violationsPerFrame[static_cast<size_t>(t)];
  EXPECT_GT(later, 10u);
  // The confluent rule renders the same deformation without a report.
  EXPECT_EQ(runSequence(ctx(), q, "ab_linked", DynamicRule::Confluent).violations, 0u);
}

namespace {
// The whole frame in one graph: deformation passes -> frame.class -> capture -> trimdyn
// resolve (or the peeling variant's walk) -> S_r update, run frame after frame. The CPU
// reference sees the same frames through a mirror scene holding the vertices the GPU
// produced (read back after each run).
void oneGraphSequence(gpu::Context& ctx, const std::string& method) {
  const Sequence q = sequence();
  const Scene s = passes::dynTrimScene(q.mesh, baseScene());
  passes::SceneGpu sg(ctx, s, kW, kH), mirror(ctx, s, kW, kH);
  const passes::DynTrimSetup setup = passes::dynTrimSetupFor(s, sg, DynamicRule::Confluent);
  passes::DynTrimState state(ctx, sg, q.mesh, setup);
  passes::DynTrimReference cpu(kW, kH, setup);
  passes::DeformPass deform(ctx, passes::deformInputOf(q.mesh, q.script, q.fields));
  passes::DeformPass::Handles dh;
  passes::DynVertexSource src;
  src.build = [&](graph::Graph& g, const passes::SceneGpu&, const passes::SceneGpu::Handles& h) {
    dh = deform.importInto(g);
    deform.build(g, dh, h.vertices, sg.meshFirstVertex(0));
  };
  src.bind = [&](gpu::GraphExecutor& ex) { deform.bind(ex, dh); };
  passes::DynTrimRunner runner(ctx, sg, state, method, params(), src);
  auto download = [&](uint32_t mesh) {
    const auto bytes = sg.vertexBuffer().download();
    std::vector<float> w(bytes.size() / 4), out;
    std::memcpy(w.data(), bytes.data(), w.size() * 4);
    for (uint32_t v = 0; v < sg.meshVertexCount(mesh); ++v)
      for (int k = 0; k < 6; ++k) out.push_back(w[6 * (sg.meshFirstVertex(mesh) + v) + k]);
    return out;
  };
  std::vector<float> refBefore = download(1);
  uint64_t shown = 0;
  for (int t = 0; t < q.script.frames; ++t) {
    SCOPED_TRACE("frame " + std::to_string(t));
    const passes::DynFrameKind kind = kindOf(q.script, t);
    deform.setFrame(static_cast<uint32_t>(t));
    state.setFrame(kind);
    const passes::DynFrameResult r = runner.run();
    const std::vector<float> cur = download(0);
    mirror.updateMeshVertices(0, cur);
    mirror.updateMeshVertices(1, refBefore);
    auto pos = [](const std::vector<float>& pn) {
      std::vector<glm::vec3> p(pn.size() / 6);
      for (size_t v = 0; v < p.size(); ++v) p[v] = {pn[6 * v], pn[6 * v + 1], pn[6 * v + 2]};
      return p;
    };
    const auto want = cpu.frame(passes::captureReference(ctx, mirror),
                                passes::movedTriangles(pos(cur), pos(refBefore), q.mesh.indices), kind);
    const passes::DynCompare c = passes::compareDynTrim(r.picks, want);
    EXPECT_EQ(c.wrong, 0u);
    EXPECT_EQ(c.flagged, 0u);
    shown += c.shown;
    // The GPU's S_r after the frame: the previous one, or this frame's S_t on a reference frame.
    const std::vector<float> refAfter = download(1);
    for (size_t v = 0; v < refAfter.size() / 6; ++v)
      for (int k = 0; k < 3; ++k)
        ASSERT_EQ(refAfter[6 * v + k], kind == passes::DynFrameKind::Follow ? refBefore[6 * v + k] : cur[6 * v + k]);
    refBefore = refAfter;
  }
  EXPECT_GT(shown, 2000u);
}
}  // namespace

TEST_F(TrimDynamic, OneGraphDeformationToolToTrimEqualsTheCpuReference) { oneGraphSequence(ctx(), "ab_linked"); }

namespace {
void csgSequence(gpu::Context& ctx, const std::string& method) {
  // Alg. 8.14 (thesis Fig. 8.15 in kind): A, a sphere pushed through itself by the strokes,
  // and B, a second sphere beside it deformed by the same strokes, each classified by the
  // dynamic rule with its own reference bit vector, combined by union, intersection and
  // difference at every gap; the GPU equals the CPU reference on every frame.
  const Sequence q = sequence();
  const glm::mat4 toB = glm::translate(glm::mat4(1.0f), glm::vec3(0.8f, 0.1f, 0.0f));
  for (passes::DynCsg op : {passes::DynCsg::Union, passes::DynCsg::Intersection, passes::DynCsg::Difference}) {
    SCOPED_TRACE(passes::dynCsgName(op));
    const Scene s = passes::dynTrimCsgScene(q.mesh, q.mesh, baseScene(), toB, {0.9f, 0.6f, 0.4f, 1.0f});
    passes::SceneGpu sg(ctx, s, kW, kH);
    const passes::DynTrimSetup setup = passes::dynTrimSetupFor(s, sg, DynamicRule::Confluent, {}, nullptr, op);
    passes::DynTrimState state(ctx, sg, q.mesh, setup, &q.mesh);
    passes::DynTrimReference cpu(kW, kH, setup);
    passes::DynTrimRunner runner(ctx, sg, state, method, params());
    std::vector<glm::vec3> refA = vec3s(q.frames[0]), refB = refA;
    uint64_t shown = 0, fromB = 0;
    for (int t = 0; t < q.script.frames; ++t) {
      SCOPED_TRACE("frame " + std::to_string(t));
      // A deforms over the first half, B over the whole sequence (one frame behind).
      const std::vector<float>& a = q.frames[static_cast<size_t>(std::min(t, 4))];
      const std::vector<float>& b = q.frames[static_cast<size_t>(std::max(t - 1, 0))];
      sg.updateMeshVertices(0, positionNormal(a, q.mesh.indices));
      sg.updateMeshVertices(2, positionNormal(b, q.mesh.indices));
      const passes::DynFrameKind kind = kindOf(q.script, t);
      state.setFrame(kind);
      const passes::ReferenceFrame ref = passes::captureReference(ctx, sg);
      std::vector<bool> moved = passes::movedTriangles(vec3s(a), refA, q.mesh.indices);
      const std::vector<bool> movedB = passes::movedTriangles(vec3s(b), refB, q.mesh.indices);
      moved.insert(moved.end(), movedB.begin(), movedB.end());
      const auto want = cpu.frame(ref, moved, kind);
      const passes::DynFrameResult r = runner.run();
      const passes::DynCompare c = passes::compareDynTrim(r.picks, want);
      EXPECT_EQ(c.wrong, 0u);
      EXPECT_EQ(c.flagged, 0u);
      shown += c.shown;
      for (const auto& px : r.picks)
        fromB += px[0] != kTrimPickNone && px[0] != kTrimPickCap && px[0] > setup.primitiveBase2[0] ? 1 : 0;
      if (kind != passes::DynFrameKind::Follow) {
        refA = vec3s(a);
        refB = vec3s(b);
      }
    }
    EXPECT_GT(shown, 1000u);
    if (op != passes::DynCsg::Difference) EXPECT_GT(fromB, 100u);  // B's surface takes part
  }
}
}  // namespace

TEST_F(TrimDynamic, CsgOfTwoDeformingSelfTrimmedSpheresEqualsTheCpuReference) { csgSequence(ctx(), "ab_linked"); }

TEST_F(TrimDynamic, DeformationPassesMatchTheCpuWarp) {
  const Sequence q = sequence();
  Scene s = baseScene();
  s.meshes = {q.mesh};
  passes::SceneGpu sg(ctx(), s, kW, kH);
  sg.updateMeshVertices(0, positionNormal(q.frames[0], q.mesh.indices));
  passes::DeformPass deform(ctx(), passes::deformInputOf(q.mesh, q.script, q.fields));
  graph::Graph g;
  const auto sh = sg.importInto(g);
  const auto dh = deform.importInto(g);
  deform.build(g, dh, sh.vertices, sg.meshFirstVertex(0));
  g.compile();
  gpu::GraphExecutor ex(ctx(), g);
  sg.bind(ex, sh);
  deform.bind(ex, dh);
  ex.record();
  const std::vector<float> start = q.frames[0];
  for (int t = 1; t < q.script.frames; ++t) {
    deform.setFrame(static_cast<uint32_t>(t));
    ex.run();
    const auto bytes = sg.vertexBuffer().download();
    std::vector<float> w(bytes.size() / 4);
    std::memcpy(w.data(), bytes.data(), w.size() * 4);
    ASSERT_EQ(w.size(), 6 * q.mesh.positions.size());  // vertex count unchanged
    const std::vector<float>& want = q.frames[static_cast<size_t>(t)];
    std::vector<float> got(want.size());
    float worst = 0.0f;
    for (size_t v = 0; v < q.mesh.positions.size(); ++v)
      for (int k = 0; k < 3; ++k) {
        got[3 * v + k] = w[6 * v + k];
        worst = std::max(worst, std::abs(w[6 * v + k] - want[3 * v + k]));
        bool far = true;
        for (size_t s2 = 0; s2 < q.fields.size(); ++s2)
          far = far && q.fields[s2].distance[v] >= static_cast<float>(q.script.strokes[s2].radius);
        if (far) EXPECT_EQ(w[6 * v + k], start[3 * v + k]) << "vertex " << v << " beyond every radius moved";
      }
    EXPECT_LT(worst, 2e-5f) << "frame " << t;
    const std::vector<float> n = anim::weightedNormals(got, q.mesh.indices);
    float worstN = 0.0f;
    for (size_t v = 0; v < q.mesh.positions.size(); ++v)
      for (int k = 0; k < 3; ++k) worstN = std::max(worstN, std::abs(w[6 * v + 3 + k] - n[3 * v + k]));
    EXPECT_LT(worstN, 1e-4f) << "frame " << t;
  }
}

// The dynamic rules on multi-pass peeling: trimdyn_f2b (Alg. 8.11-8.13 walked one depth
// layer of S_t + S_r per iteration, no fragment kept) and trimdyn_dual (the same; on the
// frames of a sequence a back end walks from the far end too, two layers per iteration):
// every frame of the sequences above, every rule, clipping and capping, shuffled draw and
// triangle order, CSG of two deforming surfaces and the one-graph deformation run, each equal
// to the CPU reference on every pixel; one suite, instantiated for both variants below.
DYN_EXACT_TEST(ConfluentTrimdynF2b, "trimdyn_f2b")
DYN_EXACT_TEST(ConfluentTrimdynDual, "trimdyn_dual")

class TrimDynamicPeel : public GpuTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(TrimDynamicPeel, EveryRuleEqualsTheCpuReference) {
  const Sequence q = sequence();
  for (DynamicRule rule : {DynamicRule::ConstructiveOr, DynamicRule::ConstructiveAnd, DynamicRule::ConstructiveAndNot,
                           DynamicRule::Homogeneous})
    runSequence(ctx(), q, GetParam(), rule);
}

TEST_P(TrimDynamicPeel, ClippedAndCappedEqualsTheCpuReference) {
  const Sequence q = sequence();
  const ClipPlane near{{0.0f, 0.0f, 0.2f}, {0.3f, 0.2f, 1.0f}, true};
  const ClipPlane far{{0.0f, 0.0f, -0.1f}, {0.0f, 0.0f, -1.0f}, true};
  for (DynamicRule rule : {DynamicRule::Confluent, DynamicRule::ConstructiveOr}) {
    runSequence(ctx(), q, GetParam(), rule, false, &near);
    runSequence(ctx(), q, GetParam(), rule, false, &far);
  }
}

TEST_P(TrimDynamicPeel, IndependentOfDrawAndTriangleOrder) {
  const Sequence q = sequence();
  for (DynamicRule rule : {DynamicRule::Confluent, DynamicRule::Homogeneous}) {
    const SeqRun a = runSequence(ctx(), q, GetParam(), rule);
    const SeqRun b = runSequence(ctx(), q, GetParam(), rule, true);
    ASSERT_EQ(a.picks.size(), b.picks.size());
    for (size_t t = 0; t < a.picks.size(); ++t) EXPECT_TRUE(a.picks[t] == b.picks[t]) << "frame " << t;
  }
}

TEST_P(TrimDynamicPeel, HomogeneousRuleReportsMovingTheTrimmedOffCap) {
  const Sequence q = sequence(R"({"vertex":0,"displacement":[0.6,0,0],"radius":0.5,"frames":[5,7]})");
  const SeqRun r = runSequence(ctx(), q, GetParam(), DynamicRule::Homogeneous);
  const SeqRun buffer = runSequence(ctx(), q, "ab_linked", DynamicRule::Homogeneous);
  EXPECT_EQ(r.violationsPerFrame, buffer.violationsPerFrame);
  uint64_t later = 0;
  for (int t = 5; t <= 7; ++t) later += r.violationsPerFrame[static_cast<size_t>(t)];
  EXPECT_GT(later, 10u);
}

TEST_P(TrimDynamicPeel, CsgOfTwoDeformingSelfTrimmedSpheresEqualsTheCpuReference) { csgSequence(ctx(), GetParam()); }

TEST_P(TrimDynamicPeel, OneGraphDeformationToolToTrimEqualsTheCpuReference) { oneGraphSequence(ctx(), GetParam()); }

TEST_P(TrimDynamicPeel, StopsAtTheBoundaryOnFramesOfASequence) {
  // GPU-side termination: on a frame of a sequence (not a reference frame) the confluent
  // rule's pixels stop at their boundary fragment, so the loop runs fewer iterations than
  // the homogeneous rule, which walks every layer (its violations may lie behind it); on
  // the first frame (kept: every layer walked) both run the same.
  const Sequence q = sequence();
  const SeqRun stop = runSequence(ctx(), q, GetParam(), DynamicRule::Confluent);
  const SeqRun all = runSequence(ctx(), q, GetParam(), DynamicRule::Homogeneous);
  ASSERT_EQ(stop.iterations.size(), all.iterations.size());
  std::printf("loop iterations per frame (confluent / homogeneous):");
  for (size_t t = 0; t < stop.iterations.size(); ++t) std::printf(" %u/%u", stop.iterations[t], all.iterations[t]);
  std::printf("\n");
  EXPECT_EQ(stop.iterations[0], all.iterations[0]);
  uint32_t fewer = 0;
  for (size_t t = 0; t < stop.iterations.size(); ++t) {
    EXPECT_LE(stop.iterations[t], all.iterations[t]) << "frame " << t;
    fewer += stop.iterations[t] < all.iterations[t] ? 1 : 0;
  }
  EXPECT_GT(fewer, 0u);
}

TEST_P(TrimDynamicPeel, FlagsAndCountsPixelsUnresolvedAtTheBound) {
  // A pixel still walking at --max-passes is flagged unresolved (never a wrong pick) and
  // counted as left at the bound; every other pixel equals the CPU reference. (1) The first
  // frame (the undeformed sphere: two layers, all walked to keep its classes) with
  // --max-passes 3 (the init pass, one layer, the shade pass). (2) The homogeneous rule
  // (every layer walked) over frames 0-3 with --max-passes 4 (two layers): frame 0 is whole,
  // so its classes are kept everywhere, and the deeper pixels of frames 1-3 are unresolved.
  // (A reference frame's unresolved pixels keep no classes, so the frames after it flag
  // them overflow where the CPU reference kept classes: not compared here.)
  const Sequence q = sequence();
  const SeqRun first = runSequence(ctx(), q, GetParam(), DynamicRule::Confluent, false, nullptr, 1, 3);
  EXPECT_GT(first.unresolved, 50u);
  const SeqRun follow = runSequence(ctx(), q, GetParam(), DynamicRule::Homogeneous, false, nullptr, 4, 4);
  EXPECT_GT(follow.unresolved, 50u);
}

INSTANTIATE_TEST_SUITE_P(Peeling, TrimDynamicPeel, ::testing::Values("trimdyn_f2b", "trimdyn_dual"),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

TEST_F(TrimDynamic, PeelingDualWalksTwoLayersPerIterationOnFramesOfASequence) {
  // The homogeneous rule walks every layer: trimdyn_dual needs no more iterations than
  // trimdyn_f2b on any frame and fewer on the frames of a sequence (both ends walk); the
  // frames that keep their classes (0 and 4) walk front to back in both.
  const Sequence q = sequence();
  const SeqRun f2b = runSequence(ctx(), q, "trimdyn_f2b", DynamicRule::Homogeneous);
  const SeqRun dual = runSequence(ctx(), q, "trimdyn_dual", DynamicRule::Homogeneous);
  ASSERT_EQ(f2b.iterations.size(), dual.iterations.size());
  std::printf("loop iterations per frame, homogeneous rule (f2b / dual):");
  for (size_t t = 0; t < f2b.iterations.size(); ++t) std::printf(" %u/%u", f2b.iterations[t], dual.iterations[t]);
  std::printf("\n");
  uint32_t fewer = 0;
  for (size_t t = 0; t < f2b.iterations.size(); ++t) {
    EXPECT_LE(dual.iterations[t], f2b.iterations[t]) << "frame " << t;
    if (t == 0 || t == 4) EXPECT_EQ(dual.iterations[t], f2b.iterations[t]) << "frame " << t;
    fewer += dual.iterations[t] < f2b.iterations[t] ? 1 : 0;
  }
  EXPECT_GT(fewer, 0u);
}
