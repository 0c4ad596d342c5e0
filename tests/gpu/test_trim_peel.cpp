// The trim variants that are their own pass nodes (trim_f2b, trim_dual, trim_2pass; thesis
// 8.1.2, Alg. 8.9, 8.10) against the CPU trim reference (passes/trim/trim_reference.h; for
// classification only, passes/peel/trim_peel.h) on lavapipe,
// validation on: the picked primitive id and the flags of every pixel exactly, in shuffled
// draw order; the passes run as the reference's layer profile predicts; the bound on passes
// reported and the pixels it stopped flagged.
#include <algorithm>
#include <numeric>

#include <glm/gtc/matrix_transform.hpp>

#include "bench.h"
#include "core/error.h"
#include "gpu_test.h"
#include "peel/trim_peel.h"
#include "reference/reference.h"
#include "scene/generators.h"
#include "test_scenes.h"
#include "trim/trim_reference.h"
#include "trim/trim_setup.h"

using namespace strata;
using strata::testing::GpuTest;
using strata::testing::shuffledTriangles;

namespace {

constexpr uint32_t kW = 96, kH = 72;

Mesh reversed(Mesh m) {
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) std::swap(m.indices[t + 1], m.indices[t + 2]);
  for (auto& n : m.normals) n = -n;
  return m;
}

Scene withObjects(std::vector<std::pair<Mesh, glm::mat4>> parts, const std::string& name) {
  Scene s;
  s.name = name;
  s.source = "<test:" + name + ">";
  for (size_t i = 0; i < parts.size(); ++i) {
    s.meshes.push_back(parts[i].first);
    SceneObject o;
    o.name = name + std::to_string(i);
    o.mesh = static_cast<uint32_t>(i);
    o.transform = parts[i].second;
    o.color = glm::vec4(0.3f + 0.2f * float(i), 0.7f, 0.5f, 1.0f);
    s.objects.push_back(o);
  }
  return s;
}

// A unit sphere whose front cap is pushed through the back of the surface: a self-crossing
// closed surface (Fig. 8.3 / 8.5 in 3D; the pushed cap crosses the back along one loop).
Mesh dentedSphere() {
  Mesh m = makeSphere(32, 24);
  for (auto& p : m.positions)
    if (p.z > 0.2f) p.z -= 2.6f * (p.z - 0.2f);
  computeNormals(m);
  return m;
}

// The test scenes: a self-crossing sphere, a self-crossing (spindle) torus, a thin plate
// (a box whose faces share depth bits at many pixels) in front of a cube, two overlapping
// cubes (w = 2 where they overlap).
std::vector<Scene> trimScenes() {
  const glm::mat4 tilt = glm::rotate(glm::mat4(1.0f), 0.5f, glm::vec3(1, 0.4f, 0));
  std::vector<Scene> out;
  out.push_back(withObjects({{dentedSphere(), glm::rotate(glm::mat4(1.0f), 0.35f, glm::vec3(0, 1, 0))}}, "dented"));
  out.push_back(withObjects({{makeTorus(0.45f, 0.7f, 40, 20), tilt}}, "spindle"));
  out.push_back(withObjects({{makeCube(), glm::scale(tilt, glm::vec3(1.2f, 0.9f, 2e-6f))},
                             {makeCube(), glm::translate(glm::mat4(1.0f), glm::vec3(0.3f, 0, -1.5f)) * tilt}},
                            "plate"));
  out.push_back(withObjects(
      {{makeCube(), tilt}, {makeCube(), glm::translate(glm::mat4(1.0f), glm::vec3(0.6f, 0.5f, 0.2f)) * tilt}},
      "overlap"));
  // Exact coplanarity: three copies of one sphere, one of them reversed (LAVAPIPE.md: equal
  // vertices give equal depth bits), so layers hold coplanar front and back fragments.
  const glm::mat4 m = glm::scale(tilt, glm::vec3(0.9f));
  out.push_back(
      withObjects({{reversed(makeSphere(20, 14)), m}, {makeSphere(20, 14), m}, {makeSphere(20, 14), m}}, "coplanar"));
  // The built-in trim scenes (passes/trim), their own clip planes aside (options() sets one).
  for (const char* name : {"selfcross", "cubeminus", "thinplate"}) out.push_back(builtinScene(name));
  return out;
}

// Pixels with a layer of coplanar fragments of both facings (the walk's order inside a
// layer matters there).
uint64_t mixedCoplanarPixels(const passes::ReferenceFrame& ref) {
  uint64_t n = 0;
  for (uint32_t p = 0; p < ref.width * ref.height; ++p) {
    bool mixed = false;
    for (uint32_t i = 1; i < ref.count(p) && !mixed; ++i) {
      const auto& a = ref.fragments[ref.begin[p] + i - 1];
      const auto& b = ref.fragments[ref.begin[p] + i];
      mixed = a[0] == b[0] && (a[3] & 1u) != (b[3] & 1u);
    }
    n += mixed;
  }
  return n;
}

// clip: 0 none, 1 near plane (the part in front of it cut), 2 near with capping, 3 far
// plane (the part behind it cut), 4 far with capping.
tools::BenchOptions options(TrimRule rule, int clip, bool classify, uint32_t maxPasses = 64) {
  tools::BenchOptions o;
  o.width = kW;
  o.height = kH;
  o.frames = 1;
  o.warmup = 0;
  o.params.effect = "trim";
  o.params.maxPasses = maxPasses;
  o.params.trimRule = rule;
  o.params.trimClip = clip > 0;
  o.params.trimPlane.point = glm::vec3(0.05f, 0.0f, clip >= 3 ? -0.2f : 0.1f);
  // Facing the camera, the part in front is cut away; facing away, the part behind.
  o.params.trimPlane.normal = glm::vec3(0.25f, 0.1f, 1.0f) * (clip >= 3 ? -1.0f : 1.0f);
  o.params.trimPlane.cap = clip == 2 || clip == 4;
  o.params.trimClassifyOnly = classify;
  return o;
}

struct TrimRun {
  tools::MethodResult result;
  std::vector<passes::TrimPeelPixel> want;
};

TrimRun runTrim(gpu::Context& ctx, const passes::SceneGpu& sg, const passes::ReferenceFrame& ref,
                const std::string& method, const tools::BenchOptions& o) {
  TrimRun r;
  r.result = tools::runMethodOn(ctx, sg, method, o, &ref);
  r.want = tools::trimExpected(ref, sg, o.params, method);
  return r;
}

uint64_t mismatches(const TrimRun& r, std::string* first) {
  uint64_t bad = 0;
  for (size_t i = 0; i < r.want.size(); ++i) {
    const uint32_t pick = r.result.trimPicks[2 * i], flags = r.result.trimPicks[2 * i + 1];
    if (pick != r.want[i].pick || flags != r.want[i].flags) {
      if (!bad && first)
        *first = "pixel " + std::to_string(i) + ": got (" + std::to_string(pick) + ", " + std::to_string(flags) +
                 "), want (" + std::to_string(r.want[i].pick) + ", " + std::to_string(r.want[i].flags) + ")";
      ++bad;
    }
  }
  return bad;
}

}  // namespace

using TrimPeel = GpuTest;

TEST_F(TrimPeel, EveryVariantPicksExactlyWhatTheReferenceDoesInShuffledOrder) {
  uint64_t shown = 0, capped = 0, differing = 0, mixed = 0;
  for (const Scene& base : trimScenes()) {
    const Scene scene = shuffledTriangles(base, 7);
    std::vector<uint32_t> order(scene.objects.size());
    std::iota(order.rbegin(), order.rend(), 0u);
    passes::SceneGpu sg(ctx(), scene, kW, kH, order);
    const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
    mixed += mixedCoplanarPixels(ref);
    for (TrimRule rule : {TrimRule::Parity, TrimRule::Positive, TrimRule::Border})
      for (int clip = 0; clip < 5; ++clip)
        for (int classify = 0; classify < 2; ++classify)
          for (const char* method : {"trim_f2b", "trim_dual", "trim_2pass"}) {
            if (std::string(method) == "trim_2pass" && !classify) continue;  // it classifies only
            const auto o = options(rule, clip, classify != 0);
            const TrimRun r = runTrim(ctx(), sg, ref, method, o);
            const std::string what = base.name + " " + trimRuleName(rule) + " clip=" + std::to_string(clip) +
                                     " classify=" + std::to_string(classify) + " " + method;
            ASSERT_EQ(r.result.trimPicks.size(), 2u * kW * kH) << what;
            std::string first;
            EXPECT_EQ(mismatches(r, &first), 0u) << what << ": " << first;
            EXPECT_EQ(r.result.trim.exactPixels, uint64_t(kW) * kH) << what;
            EXPECT_EQ(r.result.pixelsLeftAtBound, 0u) << what;
            if (!classify) {  // this file's walk (and passes model) answers as passes/trim's reference
              const auto own = passes::trimPeelReference(ref, tools::trimSetupFor(sg, o.params, method));
              uint64_t same = 0;
              for (size_t i = 0; i < own.size(); ++i)
                same += own[i].pick == r.want[i].pick && own[i].flags == r.want[i].flags;
              EXPECT_EQ(same, own.size()) << what;
            }
            for (const auto& p : r.want) {
              shown += p.pick != kTrimPickNone && p.pick != kTrimPickCap;
              capped += p.pick == kTrimPickCap;
            }
            if (classify) differing += r.result.trim.differsFromTrim;
          }
  }
  // The checks above can fail: the scenes show surfaces, caps, and places where the
  // classification alone is not the trim.
  EXPECT_GT(shown, 0u);
  EXPECT_GT(capped, 0u);
  EXPECT_GT(differing, 0u);
  EXPECT_GT(mixed, 0u);
}

TEST_F(TrimPeel, PassesRunFollowTheLayerProfile) {
  for (const Scene& base : trimScenes()) {
    const Scene scene = shuffledTriangles(base, 11);
    passes::SceneGpu sg(ctx(), scene, kW, kH);
    const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
    for (int clip = 0; clip < 5; ++clip) {
      const auto o = options(TrimRule::Border, clip, false);
      const TrimRun f2b = runTrim(ctx(), sg, ref, "trim_f2b", o);
      const TrimRun dual = runTrim(ctx(), sg, ref, "trim_dual", o);
      uint32_t front = 0, two = 0, layers = 0;
      for (const auto& p : f2b.want) {
        // DUAL: a front and a back layer per iteration, so never more than ceil(L / 2).
        EXPECT_LE(p.dualIterations, (p.layers + 1) / 2);
        front = std::max(front, p.f2bIterations);
        two = std::max(two, p.dualIterations);
        layers = std::max(layers, p.layers);
      }
      const std::string what = base.name + " clip=" + std::to_string(clip);
      // One iteration per layer (DUAL: per two) up to the deepest pixel's answer.
      EXPECT_EQ(f2b.result.layersPeeled, front) << what;
      EXPECT_EQ(dual.result.layersPeeled, two) << what;
      if (ctx().features().conditionalRendering) {
        EXPECT_EQ(f2b.result.geometryPassesRun, 1 + front + 1) << what << ": the loop must end on the GPU";
        EXPECT_EQ(dual.result.geometryPassesRun, 1 + two + 1) << what;
      }
    }
    const TrimRun twoPass = runTrim(ctx(), sg, ref, "trim_2pass", options(TrimRule::Parity, 1, true));
    EXPECT_EQ(twoPass.result.geometryPassesRun, 3u) << base.name << ": Alg. 8.9, 8.10 and the shade pass";
  }
}

TEST_F(TrimPeel, TheBoundOnPassesIsReportedAndTheStoppedPixelsFlagged) {
  const Scene scene = shuffledTriangles(trimScenes()[1], 3);  // the spindle torus
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  const uint32_t bound = 4;                                   // init + 2 iterations + shade
  const auto o = options(TrimRule::Border, 1, false, bound);  // clipped: the walks start behind layers
  for (const char* method : {"trim_f2b", "trim_dual"}) {
    const TrimRun r = runTrim(ctx(), sg, ref, method, o);
    const bool dual = std::string(method) == "trim_dual";
    uint64_t stopped = 0, flagged = 0, rightElsewhere = 0;
    for (size_t i = 0; i < r.want.size(); ++i) {
      const uint32_t need = dual ? r.want[i].dualIterations : r.want[i].f2bIterations;
      const uint32_t pick = r.result.trimPicks[2 * i], flags = r.result.trimPicks[2 * i + 1];
      if (need > bound - 2) {
        ++stopped;
        flagged += (flags & kTrimFlagUnresolved) && pick == kTrimPickNone;
      } else {
        rightElsewhere += pick == r.want[i].pick && flags == r.want[i].flags;
      }
    }
    EXPECT_GT(stopped, 0u) << method << ": the scene must need more passes than the bound";
    EXPECT_EQ(flagged, stopped) << method;
    EXPECT_EQ(r.result.pixelsLeftAtBound, stopped) << method;
    EXPECT_EQ(r.result.trim.unresolvedPixels, stopped) << method;
    EXPECT_EQ(rightElsewhere, r.want.size() - stopped) << method;
    EXPECT_EQ(r.result.geometryPassesRun, bound) << method;
  }
}

TEST_F(TrimPeel, APlainSolidIsItsOwnTrimUnderEveryRule) {
  // Without self-crossings all three rules give the plain solid: the nearest fragment.
  const Scene scene = withObjects({{makeSphere(24, 16), glm::mat4(1.0f)}}, "sphere");
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  uint64_t covered = 0;
  for (TrimRule rule : {TrimRule::Parity, TrimRule::Positive, TrimRule::Border}) {
    const TrimRun r = runTrim(ctx(), sg, ref, "trim_dual", options(rule, 0, false));
    for (uint32_t p = 0; p < kW * kH; ++p) {
      const uint32_t nearest = ref.count(p) ? ref.fragments[ref.begin[p]][2] : kTrimPickNone;
      ASSERT_EQ(r.result.trimPicks[2 * p], nearest) << trimRuleName(rule) << " pixel " << p;
      ASSERT_EQ(r.result.trimPicks[2 * p + 1], 0u) << trimRuleName(rule) << " pixel " << p;
      covered += nearest != kTrimPickNone;
    }
  }
  EXPECT_GT(covered, 0u);
}

TEST_F(TrimPeel, BadParametersAreRefusedByName) {
  const Scene scene = trimScenes()[0];
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  auto o = options(TrimRule::Parity, 1, false);
  o.params.trimPlane.normal = glm::vec3(0.0f);
  EXPECT_THROW(tools::runMethodOn(ctx(), sg, "trim_f2b", o), InputError);
  auto e = options(TrimRule::Parity, 0, false);
  e.params.effect = "oit";
  EXPECT_THROW(tools::runMethodOn(ctx(), sg, "trim_dual", e), InputError);
  auto b = options(TrimRule::Parity, 0, false, 2);
  EXPECT_THROW(tools::runMethodOn(ctx(), sg, "trim_f2b", b), InputError);
}

TEST_F(TrimPeel, TheVariantsPlugIntoTheTrimEffectPath) {
  // Method::buildTrim with the trim setup of passes/trim (the scene's rule and clip plane),
  // compared by tools::compareTrim with the CPU trim reference, as vkbench --effect trim does.
  for (const char* name : {"selfcross", "cubeminus", "thinplate"}) {
    const Scene scene = shuffledTriangles(builtinScene(name), 5);
    passes::SceneGpu sg(ctx(), scene, kW, kH);
    const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
    for (int cap = 0; cap < 2; ++cap) {
      std::optional<ClipPlane> clip = scene.clip;
      if (clip) clip->cap = cap == 1;
      const passes::TrimSetup setup = passes::trimSetupFor(scene, sg, TrimMode::Trim, std::nullopt, clip);
      const passes::TrimReference cpu = passes::trimReferenceOf(ref, setup, sg.background());
      tools::BenchOptions o = options(scene.rule, 0, false);
      for (const char* method : {"trim_f2b", "trim_dual"}) {
        const tools::TrimRun r = tools::runTrimOn(ctx(), sg, method, o, setup, &cpu);
        ASSERT_TRUE(r.supported) << method;
        EXPECT_EQ(r.accuracy.exactPixels, uint64_t(kW) * kH) << name << " cap=" << cap << " " << method;
        EXPECT_EQ(r.accuracy.wrongPixels, 0u) << name << " " << method;
        EXPECT_EQ(r.accuracy.flaggedPixels, 0u) << name << " " << method;
        EXPECT_GT(r.geometryPassesRun, 2u) << name << " " << method;
      }
      const passes::TrimSetup csg = [&] {
        passes::TrimSetup t = setup;
        t.program.mode = TrimMode::Collide;
        return t;
      }();
      EXPECT_FALSE(tools::runTrimOn(ctx(), sg, "trim_f2b", o, csg, nullptr).supported)
          << "collide is not a peel variant";
    }
  }
}
