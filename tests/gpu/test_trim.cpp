// Trim rendering, CSG, clipping / capping and collision (thesis ch. 8) on every exact
// capture, validation on: the primitive id each GPU variant shows equals the CPU trim
// reference's (passes/trim/trim_reference) on every pixel of every built-in trim scene,
// draw and primitive order shuffled; what a capture cannot hold is flagged and counted,
// never shown wrong; the thesis' properties of the static rules on real fragment lists.
#include <algorithm>
#include <filesystem>
#include <map>
#include <numeric>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "bench.h"
#include "common/fragment_capture.h"
#include "core/error.h"
#include "gpu_test.h"
#include "reference/reference.h"
#include "scene/generators.h"
#include "test_scenes.h"
#include "trim/trim_reference.h"

using namespace strata;
using strata::testing::GpuTest;
using strata::testing::shuffledTriangles;

namespace {

constexpr uint32_t kW = 96, kH = 72;

tools::BenchOptions options(const passes::ReferenceFrame& ref, uint32_t k = 64) {
  tools::BenchOptions o;
  o.width = kW;
  o.height = kH;
  o.frames = 1;
  o.warmup = 0;
  o.params.slots = std::max(ref.maxPerPixel, 1u);
  const uint64_t px = uint64_t(ref.width) * ref.height;
  o.params.poolPerPixel = static_cast<uint32_t>((ref.total() + px - 1) / px) + 1;
  o.params.k = k;
  return o;
}

// The exact captures: all of them must equal the reference on every pixel.
const char* const kExact[] = {"ab_fixed",   "ab_linked", "ab_prefix",   "sbuffer",      "kplus_array",
                              "kplus_heap", "kplus_sb",  "kb_ab_fixed", "kb_ab_linked", "kb_ab_sbuffer"};

void expectExact(gpu::Context& ctx, const Scene& scene, TrimMode mode, std::optional<TrimRule> rule, bool shuffle) {
  Scene s = shuffle ? shuffledTriangles(scene, 77) : scene;
  std::vector<uint32_t> order(s.objects.size());
  std::iota(order.begin(), order.end(), 0u);
  if (shuffle) std::reverse(order.begin(), order.end());
  passes::SceneGpu sg(ctx, s, kW, kH, order);
  const passes::ReferenceFrame ref = passes::captureReference(ctx, sg);
  const passes::TrimSetup setup = passes::trimSetupFor(s, sg, mode, rule);
  const passes::TrimReference cpu = passes::trimReferenceOf(ref, setup, sg.background());
  if (mode != TrimMode::Collide) ASSERT_GT(cpu.shownPixels + cpu.capPixels, 500u) << s.name;
  for (const char* m : kExact) {
    SCOPED_TRACE(s.name + " / " + m + (shuffle ? " (shuffled)" : ""));
    const tools::TrimRun run = tools::runTrimOn(ctx, sg, m, options(ref), setup, &cpu);
    ASSERT_TRUE(run.supported);
    EXPECT_EQ(run.accuracy.geometryOverflow, 0u);
    EXPECT_EQ(run.accuracy.flaggedPixels, 0u);
    EXPECT_EQ(run.accuracy.wrongPixels, 0u);
    EXPECT_EQ(run.accuracy.exactPixels, run.accuracy.pixels);
    EXPECT_EQ(run.accuracy.openPixels, cpu.openPixels);
    EXPECT_EQ(run.accuracy.collidingPixels, cpu.collidingPixels);
    // The image is the reference's up to the unorm rounding of one channel step.
    const ImageCompareResult d = compareImages(run.frame, cpu.image, {1, 0.0});
    EXPECT_LE(d.maxChannelDifference, 1) << "image";
  }
}

}  // namespace

using Trim = GpuTest;

// One test per scene (ctest runs them in parallel): as built, and with the triangles
// shuffled and the draw order reversed (LAVAPIPE.md: arrival order is submission order).
#define TRIM_EXACT_TEST(NAME, SCENE, MODE, RULE)                                                     \
  TEST_F(Trim, NAME) {                                                                               \
    for (bool shuffle : {false, true}) expectExact(ctx(), builtinScene(SCENE), MODE, RULE, shuffle); \
  }
TRIM_EXACT_TEST(ExactSelfCrossingBorder, "selfcross", TrimMode::Trim, TrimRule::Border)
TRIM_EXACT_TEST(ExactSelfCrossingPositive, "selfcross", TrimMode::Trim, TrimRule::Positive)
TRIM_EXACT_TEST(ExactSelfCrossingParity, "selfcross", TrimMode::Trim, TrimRule::Parity)
TRIM_EXACT_TEST(ExactCsgPair, "csgpair", TrimMode::Csg, std::nullopt)
TRIM_EXACT_TEST(ExactCubeMinusSphereCapped, "cubeminus", TrimMode::Csg, std::nullopt)
TRIM_EXACT_TEST(ExactThinPlate, "thinplate", TrimMode::Trim, TrimRule::Parity)
TRIM_EXACT_TEST(ExactNurbsBorder, "nurbs?level=1", TrimMode::Trim, TrimRule::Border)
TRIM_EXACT_TEST(ExactCollideCsgPair, "csgpair", TrimMode::Collide, std::nullopt)
TRIM_EXACT_TEST(ExactCollideCubes, "cubes", TrimMode::Collide, std::nullopt)

TEST_F(Trim, ClippingWithoutCapShowsTheInnerWallsAndFarClippingCaps) {
  Scene s = builtinScene("cubeminus");
  s.clip->cap = false;
  expectExact(ctx(), s, TrimMode::Csg, std::nullopt, false);
  // A plane whose normal points away from the eye cuts the far part; capped there.
  s.clip = ClipPlane{{0.0f, 0.0f, -0.2f}, {0.0f, 0.0f, -1.0f}, true};
  passes::SceneGpu sg(ctx(), s, kW, kH);
  EXPECT_EQ(passes::trimSetupFor(s, sg, TrimMode::Csg).clip.mode, ClipDepth::Mode::Far);
  expectExact(ctx(), s, TrimMode::Csg, std::nullopt, false);
  // Clipping a plain trim and the collision test too.
  Scene t = builtinScene("selfcross");
  t.clip = ClipPlane{{0.0f, -0.3f, 0.0f}, {0.2f, 0.3f, 1.0f}, true};
  expectExact(ctx(), t, TrimMode::Trim, TrimRule::Border, false);
  Scene u = builtinScene("csgpair");
  u.clip = ClipPlane{{0.0f, 0.0f, 0.1f}, {0.0f, 0.0f, 1.0f}, false};
  expectExact(ctx(), u, TrimMode::Collide, std::nullopt, false);
}

TEST_F(Trim, SmallKIsFlaggedAndCountedNeverWrong) {
  // k+-buffers with k below the depth: pixels whose boundary lies past the k nearest are
  // flagged (and drawn magenta), the rest still match; ab_fixed and ab_linked with too
  // little room flag or count what they lost.
  // Clipped (not capped) through the middle: the walk starts at the plane, so the boundary
  // lies past the nearest two fragments on many pixels.
  Scene s = builtinScene("selfcross");
  s.clip = ClipPlane{{0.0f, -0.3f, 0.0f}, {0.2f, 0.3f, 1.0f}, false};
  passes::SceneGpu sg(ctx(), s, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  ASSERT_GE(ref.maxPerPixel, 4u);
  for (TrimMode mode : {TrimMode::Trim, TrimMode::Collide}) {
    Scene sc = s;
    const passes::TrimSetup setup = passes::trimSetupFor(sc, sg, mode, TrimRule::Border);
    const passes::TrimReference cpu = passes::trimReferenceOf(ref, setup, sg.background());
    for (const char* m : {"kplus_array", "kplus_heap", "kplus_sb", "kb_ab_linked", "ab_fixed"}) {
      SCOPED_TRACE(m);
      tools::BenchOptions o = options(ref, 2);
      o.params.slots = 2;
      const tools::TrimRun run = tools::runTrimOn(ctx(), sg, m, o, setup, &cpu);
      EXPECT_EQ(run.accuracy.wrongPixels, 0u);
      EXPECT_GT(run.accuracy.flaggedPixels, 0u);
      EXPECT_EQ(run.accuracy.exactPixels + run.accuracy.flaggedPixels >= run.accuracy.pixels, true);
      uint64_t magenta = 0;
      for (size_t p = 0; p < run.picks.size(); ++p)
        if (run.picks[p][1] & kTrimFlagOverflow) {
          const uint8_t* px = &run.frame.pixels[p * 4];
          magenta += px[0] == 255 && px[1] == 0 && px[2] == 255 ? 1 : 0;
        }
      EXPECT_EQ(magenta, run.accuracy.flaggedPixels);
      if (mode == TrimMode::Trim && std::string(m) != "ab_fixed")
        EXPECT_GT(run.accuracy.exactPixels, run.accuracy.pixels / 2) << "the nearest two decide most pixels";
    }
  }
}

namespace {
// Per pixel, whether each fragment of the reference list is part of the trim (its two
// sides classify differently), for one object with rule `rule`.
std::vector<std::vector<bool>> trimFlags(const passes::ReferenceFrame& ref, TrimRule rule, std::vector<int>* wBefore) {
  std::vector<std::vector<bool>> out(ref.width * ref.height);
  for (uint32_t p = 0; p < ref.width * ref.height; ++p) {
    int w = 0;
    for (uint32_t i = 0; i < ref.count(p); ++i) {
      const auto& f = ref.fragments[ref.begin[p] + i];
      const int step = (f[3] & 1u) ? 1 : -1;
      out[p].push_back(staticRuleInside(w, rule) != staticRuleInside(w + step, rule));
      if (wBefore) wBefore->push_back(w);
      w += step;
    }
  }
  return out;
}
}  // namespace

TEST_F(Trim, ThesisPropertiesOnTheSelfCrossingSphere) {
  // Larger than the other tests, so that the triangles along the crossing loop cover
  // pixels on both of its sides.
  constexpr uint32_t W = 320, H = 240;
  const Scene s = builtinScene("selfcross");
  passes::SceneGpu sg(ctx(), s, W, H);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  Scene flipped = s;
  flipObject(flipped, 0);
  passes::SceneGpu sgf(ctx(), flipped, W, H);
  const passes::ReferenceFrame reff = passes::captureReference(ctx(), sgf);
  ASSERT_EQ(ref.total(), reff.total());

  // Theorem 8.1 on the surface: fragments of one triangle whose w in front differs by one
  // (the triangle is cut by a crossing edge between them) have opposite trim membership
  // under the alternating border; such triangles must exist (the surface crosses itself).
  std::vector<int> wb;
  const auto border = trimFlags(ref, TrimRule::Border, &wb);
  std::map<uint32_t, std::vector<std::pair<int, bool>>> byPrim;
  size_t at = 0;
  for (uint32_t p = 0; p < W * H; ++p)
    for (uint32_t i = 0; i < ref.count(p); ++i, ++at) {
      const auto& f = ref.fragments[ref.begin[p] + i];
      byPrim[f[2]].emplace_back(wb[at], border[p][i]);
    }
  uint32_t crossed = 0;
  for (const auto& [prim, v] : byPrim) {
    bool seen = false;
    for (size_t a = 0; a < v.size(); ++a)
      for (size_t b = a + 1; b < v.size(); ++b)
        if (std::abs(v[a].first - v[b].first) == 1) {
          EXPECT_NE(v[a].second, v[b].second) << "primitive " << prim;
          seen = true;
        }
    crossed += seen ? 1 : 0;
  }
  EXPECT_GT(crossed, 10u) << "triangles cut by the crossing loop";

  // Reversing the orientation gives the complement of the trim (alternating border).
  const auto borderFlipped = trimFlags(reff, TrimRule::Border, nullptr);
  for (uint32_t p = 0; p < W * H; ++p) {
    ASSERT_EQ(ref.count(p), reff.count(p));
    for (uint32_t i = 0; i < ref.count(p); ++i) EXPECT_NE(border[p][i], borderFlipped[p][i]);
  }
  // Parity is orientation invariant: the GPU shows the same primitive on both.
  for (const char* m : {"ab_prefix", "kplus_array"}) {
    const auto a =
        tools::runTrimOn(ctx(), sg, m, options(ref), passes::trimSetupFor(s, sg, TrimMode::Trim, TrimRule::Parity));
    const auto b = tools::runTrimOn(ctx(), sgf, m, options(reff),
                                    passes::trimSetupFor(flipped, sgf, TrimMode::Trim, TrimRule::Parity));
    ASSERT_EQ(a.picks.size(), b.picks.size());
    EXPECT_TRUE(a.picks == b.picks) << m;
  }
  // The GPU on the flipped surface shows the complement's nearest boundary (positive ~ border here).
  {
    const auto setup = passes::trimSetupFor(flipped, sgf, TrimMode::Trim, TrimRule::Border);
    const auto cpu = passes::trimReferenceOf(reff, setup, sgf.background());
    const auto run = tools::runTrimOn(ctx(), sgf, "ab_linked", options(reff), setup, &cpu);
    EXPECT_EQ(run.accuracy.wrongPixels, 0u);
    EXPECT_EQ(run.accuracy.exactPixels, run.accuracy.pixels);
  }
}

TEST_F(Trim, TwoEnclosingBoxesGiveTheComplementOfTheSolid) {
  // The self-crossing sphere inside two boxes of the same orientation: w + 2 inside the
  // boxes, so under the alternating border every gap between the boxes' walls flips.
  Scene s = builtinScene("selfcross");
  const uint32_t box = static_cast<uint32_t>(s.meshes.size());
  s.meshes.push_back(makeCube());
  for (float k : {1.9f, 2.1f})
    s.objects.push_back(
        SceneObject{"box" + std::to_string(k), box, glm::scale(glm::mat4(1.0f), glm::vec3(k, 2.0f * k, k))});
  s.camera.eye = {0.5f, 0.3f, 1.5f};  // inside the boxes, looking at the sphere
  s.camera.target = {0.0f, -0.3f, 0.0f};
  s.camera.nearPlane = 0.05f;
  passes::SceneGpu sg(ctx(), s, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  // Each ray starts inside both boxes (w = 2 from the eye on) and leaves them at the end.
  uint64_t compared = 0;
  for (uint32_t p = 0; p < kW * kH; ++p) {
    const uint32_t n = ref.count(p);
    int wSolid = 0, wAll = 2;  // the eye is inside both boxes
    for (uint32_t i = 0; i < n; ++i) {
      const auto& f = ref.fragments[ref.begin[p] + i];
      const int step = (f[3] & 1u) ? 1 : -1;
      if ((f[3] >> 8) == 0) {
        wSolid += step;
        wAll += step;
        EXPECT_NE(staticRuleInside(wSolid, TrimRule::Border), staticRuleInside(wAll, TrimRule::Border));
        ++compared;
      } else {
        wAll += step;  // a box wall: leaving the boxes
      }
    }
    EXPECT_EQ(wAll, 0) << "pixel " << p;
  }
  EXPECT_GT(compared, 1000u);
}

TEST_F(Trim, AllRulesGiveThePlainSolidWithoutSelfCrossings) {
  // cubeminus' cube and ball: closed, outward, no self-crossing.
  // (Not the thin plate: at grazing angles its back face rasterizes a few ULP in front of
  // its front face on some pixels, an inverted pair that only parity reads as the plate.)
  for (const char* name : {"cubeminus"}) {
    Scene s = builtinScene(name);
    s.clip.reset();
    s.csg.reset();
    passes::SceneGpu sg(ctx(), s, kW, kH);
    const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
    // Per object (CSG union of the objects, each with the rule) the shown surface is the
    // nearest fragment, for every rule.
    CsgExpr u{CsgExpr::Op::Union, 0, {}};
    for (uint32_t o = 0; o < s.objects.size(); ++o) u.children.push_back(CsgExpr{CsgExpr::Op::Object, o, {}});
    s.csg = u;
    for (TrimRule rule : {TrimRule::Parity, TrimRule::Positive, TrimRule::Border}) {
      const auto setup = passes::trimSetupFor(s, sg, TrimMode::Csg, rule);
      const auto cpu = passes::trimReferenceOf(ref, setup, sg.background());
      EXPECT_EQ(cpu.openPixels, 0u) << name;
      // The plain solid: the nearest surface, the first depth whose fragments do not cancel
      // (an exactly coplanar front and back face of the plate enclose nothing).
      uint32_t ties = 0;
      for (uint32_t p = 0; p < kW * kH; ++p) {
        const passes::FragmentWords* f = ref.fragments.data() + ref.begin[p];
        uint32_t want = kTrimPickNone;
        for (uint32_t i = 0, n = ref.count(p); i < n && want == kTrimPickNone;) {
          uint32_t j = i;
          int sum = 0;
          for (; j < n && f[j][0] == f[i][0]; ++j) sum += (f[j][3] & 1u) ? 1 : -1;
          if (sum != 0) want = f[i][2];
          ties += j - i > 1 ? 1 : 0;
          i = j;
        }
        ASSERT_EQ(cpu.pixels[p].pick, want) << name << " pixel " << p;
      }
      (void)ties;
      const auto run = tools::runTrimOn(ctx(), sg, "sbuffer", options(ref), setup, &cpu);
      EXPECT_EQ(run.accuracy.exactPixels, run.accuracy.pixels) << name;
    }
  }
}

TEST_F(Trim, CollideFindsTheOverlappingPair) {
  const Scene s = builtinScene("csgpair");
  passes::SceneGpu sg(ctx(), s, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  const auto setup = passes::trimSetupFor(s, sg, TrimMode::Collide);
  const auto cpu = passes::trimReferenceOf(ref, setup, sg.background());
  ASSERT_EQ(cpu.collidingPairs.size(), 1u);
  EXPECT_EQ(cpu.collidingPairs[0], std::make_pair(0u, 1u));
  EXPECT_GT(cpu.collidingPixels, 100u);
  const auto run = tools::runTrimOn(ctx(), sg, "ab_linked", options(ref), setup, &cpu);
  EXPECT_EQ(run.accuracy.collidingPixels, cpu.collidingPixels);
  EXPECT_EQ(run.accuracy.exactPixels, run.accuracy.pixels);
}

TEST_F(Trim, RealMeshMinusABoxCountsItsOpenPixels) {
  // Wuson (assimp-testmodels) is not closed: the rays through its holes end with w != 0,
  // counted as open by the reference and by every capture alike, never silently drawn.
  const std::string file = std::string(STRATA_SOURCE_DIR) + "/assets/scenes/trim_wuson_box.json";
  if (!std::filesystem::exists("/usr/share/assimp/models/PLY/Wuson.ply"))
    GTEST_SKIP() << "assimp-testmodels not installed (tools/setup/deps.sh installs it)";
  const Scene s = loadScene(file);
  passes::SceneGpu sg(ctx(), s, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  const auto setup = passes::trimSetupFor(s, sg, TrimMode::Csg);
  const auto cpu = passes::trimReferenceOf(ref, setup, sg.background());
  EXPECT_GT(cpu.openPixels, 0u);
  EXPECT_GT(cpu.shownPixels, 500u);
  for (const char* m : {"ab_prefix", "ab_linked", "kplus_heap"}) {
    const auto run = tools::runTrimOn(ctx(), sg, m, options(ref), setup, &cpu);
    EXPECT_EQ(run.accuracy.exactPixels, run.accuracy.pixels) << m;
    EXPECT_EQ(run.accuracy.openPixels, cpu.openPixels) << m;
  }
}
