// Issue 13: the frame builder (passes/frame) and the automatic method choice. Graph contents
// per scene (what is present, what is absent), the image against the exact reference
// composite, the auto choice per scene, and that auto never misses its requirement.
#include <algorithm>
#include <numeric>
#include <random>

#include "bench.h"
#include "common/exact_sizing.h"
#include "common/scene_gpu.h"
#include "core/error.h"
#include "frame/auto_method.h"
#include "frame/frame.h"
#include "gpu_test.h"
#include "reference/reference.h"
#include "scene/generators.h"
#include "scene/scene.h"

#include <glm/gtc/matrix_transform.hpp>

using namespace strata;
using strata::testing::GpuTest;

namespace {

constexpr uint32_t kW = 128, kH = 96;

// A mostly opaque scene: a back wall, two opaque boxes, one transparent ball in front.
const char* kMixed = R"({"name": "mixed", "meshes": {"box": {"generator": "cube"},
    "ball": {"generator": "sphere", "slices": 24, "stacks": 12}, "wall": {"generator": "quad"}},
  "objects": [
    {"name": "wall", "mesh": "wall", "translate": [0, 0, -1.5], "scale": 3, "color": [0.7, 0.7, 0.6]},
    {"name": "box1", "mesh": "box", "translate": [-0.6, 0, 0], "rotate_deg": [20, 30, 0], "scale": 0.6, "color": [0.8, 0.3, 0.2]},
    {"name": "box2", "mesh": "box", "translate": [0.7, -0.2, -0.4], "rotate_deg": [10, 50, 0], "scale": 0.5, "color": [0.2, 0.5, 0.8]},
    {"name": "glass", "mesh": "ball", "translate": [0.1, 0.1, 0.6], "scale": 0.7, "color": [0.3, 0.9, 0.4], "alpha": 0.45}
  ],
  "camera": {"eye": [0, 0.3, 4], "target": [0, 0, 0], "fovy_deg": 45, "near": 0.5, "far": 20}})";

Scene mixed(const std::string& extra = "") {
  std::string s = kMixed;
  if (!extra.empty()) s.insert(s.rfind('}'), extra);
  return parseScene(s, "mixed.json", ".");
}

std::vector<uint32_t> shuffled(size_t n, uint32_t seed) {
  std::vector<uint32_t> o(n);
  std::iota(o.begin(), o.end(), 0u);
  std::mt19937 rng(seed);
  std::shuffle(o.begin(), o.end(), rng);
  return o;
}

bool hasPass(const std::vector<std::string>& passes, const std::string& part) {
  return std::any_of(passes.begin(), passes.end(),
                     [&](const std::string& p) { return p.find(part) != std::string::npos; });
}

int maxDiff(const ImageRGBA8& a, const ImageRGBA8& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  int d = 0;
  for (size_t i = 0; i < a.pixels.size() && i < b.pixels.size(); ++i)
    d = std::max(d, std::abs(int(a.pixels[i]) - int(b.pixels[i])));
  return d;
}

// The device's cost model, calibrated once per test binary (a short run) unless cached.
const passes::CostModel& model(gpu::Context& ctx) {
  static passes::CostModel m = passes::loadOrCalibrateCostModel(ctx);
  return m;
}

}  // namespace

class FrameTest : public GpuTest {};

TEST_F(FrameTest, OpaqueOnlyHasNoCapture) {
  Scene s = mixed();
  s.objects.pop_back();  // no transparent object left
  passes::FrameOptions o;
  o.width = kW;
  o.height = kH;
  passes::Frame f(ctx(), s, o);
  const auto live = f.livePasses();
  EXPECT_TRUE(hasPass(live, "zbuffer"));
  EXPECT_FALSE(hasPass(live, "resolve"));
  EXPECT_FALSE(hasPass(live, "store"));
  EXPECT_FALSE(hasPass(live, "composite"));
  EXPECT_EQ(live.size(), 2u) << f.dot();  // zbuffer, readback
  EXPECT_TRUE(f.plan().transparentMethod.empty());
  EXPECT_FALSE(f.plan().choice.has_value());  // nothing to choose: auto measured nothing
}

TEST_F(FrameTest, MixedSceneCapturesOnlyTheTransparentObject) {
  const Scene s = mixed();
  passes::FrameOptions o;
  o.width = kW;
  o.height = kH;
  o.method = "ab_linked";
  o.params.poolPerPixel = 8;
  o.drawOrder = shuffled(s.objects.size(), 3);
  passes::Frame f(ctx(), s, o);
  ASSERT_EQ(f.plan().opaque.size(), 3u);
  ASSERT_EQ(f.plan().transparent.size(), 1u);
  const auto live = f.livePasses();
  EXPECT_TRUE(hasPass(live, "zbuffer"));
  EXPECT_TRUE(hasPass(live, "ab_linked.store"));
  EXPECT_TRUE(hasPass(live, "resolve_over"));
  EXPECT_TRUE(hasPass(live, "frame.composite"));
  EXPECT_FALSE(hasPass(live, "resolve_oit"));
  EXPECT_FALSE(hasPass(live, "trim") || hasPass(live, "csg") || hasPass(live, "collide") || hasPass(live, "coplanar"));
  EXPECT_NE(f.dot().find("frame.composite"), std::string::npos);
  f.run();

  // The exact reference of the whole scene: opaque objects have alpha 1, so its composite is
  // the frame: transparent fragments in front of the nearest opaque one over its colour.
  passes::SceneGpu all(ctx(), s, kW, kH, o.drawOrder);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), all);
  // Two 8-bit roundings (the premultiplied capture image, then the composite) against one.
  EXPECT_LE(maxDiff(f.image(), ref.transparency), 2);

  // The fixed-method frame (every object captured) holds every fragment; the scene-driven
  // one only the transparent ball's in front of the opaque depth.
  passes::FrameOptions all_ = o;
  all_.captureEverything = true;
  all_.params.poolPerPixel = 16;
  passes::Frame fixed(ctx(), s, all_);
  fixed.run();
  EXPECT_FALSE(hasPass(fixed.livePasses(), "zbuffer"));
  EXPECT_LE(maxDiff(fixed.image(), ref.transparency), 1);
  EXPECT_LT(f.bytesHeld(), fixed.bytesHeld());  // the capture's pool
}

TEST_F(FrameTest, TransparentOnlyMatchesTheReference) {
  const Scene s = builtinScene("default", float(kW) / kH);
  for (const std::string m : {"ab_prefix", "kplus_array"}) {
    passes::FrameOptions o;
    o.width = kW;
    o.height = kH;
    o.method = m;
    o.params.k = 16;
    o.drawOrder = shuffled(s.objects.size(), 11);
    passes::Frame f(ctx(), s, o);
    const auto live = f.livePasses();
    EXPECT_FALSE(hasPass(live, "zbuffer")) << m;
    EXPECT_FALSE(hasPass(live, "composite")) << m;
    EXPECT_TRUE(hasPass(live, "resolve_oit")) << m;
    f.run();
    passes::SceneGpu all(ctx(), s, kW, kH, o.drawOrder);
    const auto ref = passes::captureReference(ctx(), all);
    ASSERT_LE(ref.maxPerPixel, 16u);
    EXPECT_LE(maxDiff(f.image(), ref.transparency), 1) << m;
  }
}

TEST_F(FrameTest, EffectsOnlyWhereAsked) {
  // The coplanarity check on one object: its detector pass, nothing else added.
  {
    const Scene s = mixed();
    Scene c = s;
    c.objects[3].checkCoplanarity = true;
    passes::FrameOptions o;
    o.width = kW;
    o.height = kH;
    o.method = "ab_prefix";
    passes::Frame f(ctx(), c, o);
    EXPECT_TRUE(hasPass(f.livePasses(), "resolve_coplanar"));
    // One instance of a method per graph: the detector's capture is another exact one.
    EXPECT_EQ(f.plan().transparentMethod, "ab_prefix");
    EXPECT_EQ(f.plan().coplanarMethod, "sbuffer");
    EXPECT_FALSE(hasPass(f.livePasses(), "trim"));
    f.run();
    EXPECT_EQ(f.coplanarityImage().width, kW);
    passes::Frame plain(ctx(), s, o);
    EXPECT_FALSE(hasPass(plain.livePasses(), "coplanar"));
    EXPECT_EQ(plain.coplanarityImage().width, 0u);
    EXPECT_LT(plain.livePasses().size(), f.livePasses().size());
  }
  // A trim request: the selfcross scene's objects marked "trim" get the trim effect, and the
  // picks equal the whole-scene trim of the same objects.
  {
    Scene s = builtinScene("selfcross", float(kW) / kH);
    for (auto& ob : s.objects) ob.trim = true;
    passes::FrameOptions o;
    o.width = kW;
    o.height = kH;
    o.method = "ab_linked";
    o.params.poolPerPixel = 16;
    passes::Frame f(ctx(), s, o);
    EXPECT_EQ(f.plan().effectMode, TrimMode::Trim);
    EXPECT_TRUE(hasPass(f.livePasses(), "resolve_trim"));
    EXPECT_FALSE(hasPass(f.livePasses(), "zbuffer"));
    f.run();
    const auto picks = f.picks();
    ASSERT_EQ(picks.size(), size_t(kW) * kH);
    uint64_t shown = 0;
    for (const auto& p : picks) shown += p[0] != kTrimPickNone ? 1 : 0;
    EXPECT_GT(shown, 0u);
  }
  // A csg expression: the operands through the effect, the other objects (none here) not.
  {
    const Scene s = builtinScene("cubeminus", float(kW) / kH);
    passes::FrameOptions o;
    o.width = kW;
    o.height = kH;
    o.method = "ab_prefix";
    passes::Frame f(ctx(), s, o);
    EXPECT_EQ(f.plan().effectMode, TrimMode::Csg);
    EXPECT_TRUE(hasPass(f.livePasses(), "resolve_csg"));
  }
}

TEST_F(FrameTest, EffectIsCompositedByDepth) {
  // The self-crossing surface trimmed (the effect), with an opaque ball between the camera and
  // part of it (the effect must be hidden there), a glass ball in front of another part (the
  // glass must show over the effect), a glass ball behind it (hidden where the effect is) and
  // an opaque ball far behind (the effect shows over it). Under the earlier compositing (the
  // effect's image laid over the frame) the occluded and the glazed parts showed the bare effect.
  Scene s = builtinScene("selfcross", float(kW) / kH);
  for (auto& ob : s.objects) ob.trim = true;
  const uint32_t effectObjects = static_cast<uint32_t>(s.objects.size());
  const glm::vec3 eye = s.camera.eye, dir = glm::normalize(s.camera.target - s.camera.eye);
  const glm::vec3 right = glm::normalize(glm::cross(dir, s.camera.up));
  s.meshes.push_back(makeSphere(32, 16));
  const uint32_t ball = static_cast<uint32_t>(s.meshes.size() - 1);
  const auto add = [&](const char* name, glm::vec3 at, float radius, glm::vec4 color) {
    SceneObject o;
    o.name = name;
    o.mesh = ball;
    o.transform = glm::scale(glm::translate(glm::mat4(1.0f), at), glm::vec3(radius));
    o.color = color;
    s.objects.push_back(o);
    return static_cast<uint32_t>(s.objects.size() - 1);
  };
  const uint32_t occluder = add("occluder", eye + 1.6f * dir + 0.35f * right, 0.25f, {0.1f, 0.8f, 0.2f, 1.0f});
  const uint32_t glassFront = add("glass_front", eye + 1.6f * dir - 0.35f * right, 0.25f, {0.2f, 0.3f, 0.9f, 0.5f});
  add("glass_back", s.camera.target + 2.4f * dir, 0.5f, {0.9f, 0.9f, 0.1f, 0.5f});
  add("wall", s.camera.target + 6.0f * dir, 2.5f, {0.6f, 0.6f, 0.6f, 1.0f});

  passes::FrameOptions o;
  o.width = kW;
  o.height = kH;
  o.method = "ab_linked";
  o.params.poolPerPixel = 16;
  o.drawOrder = shuffled(s.objects.size(), 7);
  passes::Frame f(ctx(), s, o);
  EXPECT_TRUE(hasPass(f.livePasses(), "frame.effect_depth")) << f.dot();
  EXPECT_TRUE(hasPass(f.livePasses(), "frame.composite"));
  f.run();
  const ImageRGBA8 frame = f.image();

  // The parts on their own: the effect alone (its image and picks), the occluder alone, the
  // front glass alone (where it covers), the scene without the effect.
  const auto only = [&](const std::vector<uint32_t>& objects) {
    passes::FrameOptions oo = o;
    oo.drawOrder.clear();
    passes::Frame p(ctx(), passes::subScene(s, objects), oo);
    p.run();
    return std::make_pair(p.image(), p.picks());
  };
  std::vector<uint32_t> effectIds(effectObjects), rest;
  std::iota(effectIds.begin(), effectIds.end(), 0u);
  for (uint32_t i = effectObjects; i < s.objects.size(); ++i) rest.push_back(i);
  const auto [effect, picks] = only(effectIds);
  const ImageRGBA8 occ = only({occluder}).first, glass = only({glassFront}).first;
  const ImageRGBA8 withoutEffect = only(rest).first;
  ASSERT_EQ(picks.size(), size_t(kW) * kH);
  EXPECT_EQ(f.picks(), picks);  // the effect computes over its own objects only

  const glm::vec4 bg = s.background;
  const auto isBackground = [&](const ImageRGBA8& im, size_t px) {
    return std::abs(int(im.pixels[px * 4]) - int(bg.r * 255.0f + 0.5f)) <= 1 &&
           std::abs(int(im.pixels[px * 4 + 1]) - int(bg.g * 255.0f + 0.5f)) <= 1 &&
           std::abs(int(im.pixels[px * 4 + 2]) - int(bg.b * 255.0f + 0.5f)) <= 1;
  };
  const auto diff = [&](const ImageRGBA8& a, const ImageRGBA8& b, size_t px) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a.pixels[px * 4 + c]) - int(b.pixels[px * 4 + c])));
    return d;
  };
  uint64_t hidden = 0, shown = 0, glazed = 0, elsewhere = 0;
  uint64_t wrongHidden = 0, wrongShown = 0, wrongGlazed = 0, wrongElsewhere = 0;
  for (size_t px = 0; px < size_t(kW) * kH; ++px) {
    const bool effectHere = picks[px][0] != kTrimPickNone;
    if (!isBackground(occ, px)) {
      // The occluder is nearer than everything: the frame is the occluder.
      wrongHidden += diff(frame, occ, px) > 1 ? 1 : 0;
      hidden += effectHere ? 1 : 0;
    } else if (effectHere && !isBackground(glass, px)) {
      // The glass in front of the effect: composited over it, so not the bare effect.
      wrongGlazed += diff(frame, effect, px) <= 8 ? 1 : 0;
      ++glazed;
    } else if (effectHere) {
      // The effect in front of the far glass and the wall: the effect's own colour.
      wrongShown += diff(frame, effect, px) > 1 ? 1 : 0;
      ++shown;
    } else {
      wrongElsewhere += diff(frame, withoutEffect, px) > 2 ? 1 : 0;
      ++elsewhere;
    }
  }
  EXPECT_EQ(wrongHidden, 0u) << "pixels under the occluder that are not the occluder";
  EXPECT_EQ(wrongGlazed, 0u) << "effect pixels behind the front glass that show the bare effect";
  EXPECT_EQ(wrongShown, 0u) << "effect pixels in front of everything that are not the effect";
  EXPECT_EQ(wrongElsewhere, 0u) << "pixels without the effect that are not the frame without it";
  // The scene exercises every case.
  EXPECT_GT(hidden, 50u);
  EXPECT_GT(glazed, 50u);
  EXPECT_GT(shown, 200u);
  EXPECT_GT(elsewhere, 200u);
}

TEST_F(FrameTest, AutoChoosesPerScene) {
  const auto& m = model(ctx());
  EXPECT_EQ(m.device, ctx().deviceName());
  for (const auto& name : passes::autoCandidates()) EXPECT_TRUE(m.has(name)) << name;
  // Exact on the default scene: a method that keeps every fragment.
  const Scene d = builtinScene("default", float(kW) / kH);
  const auto exact = passes::chooseMethodFor(ctx(), d, kW, kH, AccuracyRequirement{}, 0, m);
  EXPECT_NE(exact.line.find("auto -> " + exact.chosen.method + ": exact required"), std::string::npos) << exact.line;
  EXPECT_GT(exact.chosen.predictedMs, 0.0);
  EXPECT_EQ(exact.stats.fragments, passes::countFragments(ctx(), passes::SceneGpu(ctx(), d, kW, kH)));
  // k-nearest: the k+-buffers take k = K (or the max, when smaller).
  AccuracyRequirement k4;
  k4.kind = AccuracyRequirement::Kind::KNearest;
  k4.k = 4;
  const auto kn = passes::chooseMethodFor(ctx(), d, kW, kH, k4, 0, m);
  for (const auto& c : kn.considered)
    if (c.method.rfind("kplus", 0) == 0) EXPECT_EQ(c.params.k, std::min(4u, kn.stats.maxPerPixel)) << c.method;
  // A budget that only the smallest fits picks the smallest; one that none fits is refused.
  uint64_t smallest = UINT64_MAX;
  std::string smallestName;
  for (const auto& c : exact.considered)
    if (c.predictedMs >= 0 && c.bytes < smallest) smallest = c.bytes, smallestName = c.method;
  const auto tight = passes::chooseMethodFor(ctx(), d, kW, kH, AccuracyRequirement{}, smallest, m);
  EXPECT_LE(tight.chosen.bytes, smallest);
  EXPECT_NE(tight.line.find("fits"), std::string::npos);
  try {
    passes::chooseMethodFor(ctx(), d, kW, kH, AccuracyRequirement{}, smallest / 4, m);
    ADD_FAILURE() << "a budget below every candidate accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no method meets 'exact' within"), std::string::npos) << e.what();
  }
  // The frame builder's default is auto, with the choice in its plan.
  passes::FrameOptions o;
  o.width = kW;
  o.height = kH;
  o.costModel = &m;
  passes::Frame f(ctx(), mixed(), o);
  ASSERT_TRUE(f.plan().choice.has_value());
  EXPECT_EQ(f.plan().transparentMethod, f.plan().choice->chosen.method);
  EXPECT_NE(f.plan().summary().find("auto -> "), std::string::npos);
}

TEST_F(FrameTest, AutoNeverMissesTheRequirement) {
  const auto& m = model(ctx());
  struct Case {
    std::string scene;
    std::string req;
    uint64_t budgetPerPixel = 0;  // bytes per pixel (0: none); 150 B: only peeling fits a deep scene
  };
  const Case cases[] = {{"default", "exact"},
                        {"cubes", "exact"},
                        {"threecubes", "exact"},
                        {"synthetic?n=24", "exact"},
                        {"synthetic?n=24", "exact", 150},
                        {"synthetic?n=12&pd=0.5", "exact", 150},
                        {"peelstack?slices=24&layers=6", "exact", 150},
                        {"default", "k-nearest:3"},
                        {"quads", "k-nearest:5"},
                        {"default", "approximate:8"},
                        {"quads", "approximate:30"},
                        {"synthetic?n=24", "approximate:40", 150}};
  for (const Case& c : cases) {
    const Scene s = builtinScene(c.scene, float(kW) / kH);
    const AccuracyRequirement req = parseAccuracy(c.req, "test", "req");
    const auto choice = passes::chooseMethodFor(ctx(), s, kW, kH, req, c.budgetPerPixel * kW * kH, m);
    if (c.budgetPerPixel) EXPECT_LE(choice.chosen.bytes, c.budgetPerPixel * kW * kH) << choice.line;
    tools::BenchOptions bo;
    bo.width = kW;
    bo.height = kH;
    bo.frames = 1;
    bo.warmup = 0;
    bo.params = choice.chosen.params;
    const auto ref = tools::referenceFor(ctx(), s, bo);
    const auto r = tools::runMethod(ctx(), s, choice.chosen.method, bo, &ref);
    const auto& a = r.accuracy;
    ASSERT_TRUE(r.supported) << r.skipReason;
    EXPECT_EQ(a.geometryOverflow, 0u) << c.scene << " " << c.req << " " << choice.line;
    EXPECT_EQ(a.resolveOverflow, 0u) << choice.line;
    if (req.kind == AccuracyRequirement::Kind::Approximate) {
      EXPECT_LE(a.transparencyError.maxChannelDifference, int(req.maxImageError)) << choice.line;
    } else if (!a.listsCompared) {
      // Peeling composited pass by pass: every fragment composited, the image the reference's.
      EXPECT_EQ(a.captured, ref.total()) << c.scene << " " << choice.line;
      EXPECT_LE(a.transparencyError.maxChannelDifference, 1) << c.scene << " " << choice.line;
      EXPECT_EQ(r.pixelsLeftAtBound, 0u) << choice.line;
    } else {
      // Exact: every list right; k-nearest: the k (<= K when the max is smaller) nearest right.
      EXPECT_EQ(a.exactPixels, a.pixels) << c.scene << " " << c.req << " " << choice.line;
      if (req.kind == AccuracyRequirement::Kind::KNearest && choice.chosen.method.rfind("kplus", 0) == 0)
        EXPECT_EQ(choice.chosen.params.k, std::min(req.k, ref.maxPerPixel));
    }
  }
}

TEST_F(FrameTest, AutoTakesPeelingWhenOnlyItFitsTheBudget) {
  const auto& m = model(ctx());
  for (const auto& name : passes::peelingCandidates()) EXPECT_TRUE(m.has(name)) << name;
  // 24 fragments on every pixel: an exact A-buffer needs >= 8 + 16 x 24 B per pixel, a k+-buffer
  // 8 + 16 x 24; peeling composited pass by pass ~140 B whatever the depth complexity.
  const Scene deep = builtinScene("synthetic?n=24", float(kW) / kH);
  const uint64_t budget = 200ull * kW * kH;
  const auto c = passes::chooseMethodFor(ctx(), deep, kW, kH, AccuracyRequirement{}, budget, m);
  EXPECT_TRUE(c.chosen.method == "f2b" || c.chosen.method == "dual") << c.line;
  EXPECT_TRUE(c.chosen.params.peelComposite);
  EXPECT_EQ(c.chosen.params.maxPasses, passes::peelPassesFor(c.chosen.method, c.stats.maxPerPixel));
  EXPECT_TRUE(c.stats.cpFullResolution()) << "a peeling choice must rest on Cp of every pixel";
  EXPECT_NE(c.line.find("geometry passes"), std::string::npos) << c.line;
  for (const auto& cand : c.considered)
    if (cand.method.rfind("ab_", 0) == 0 || cand.method.rfind("kplus", 0) == 0)
      EXPECT_LT(cand.predictedMs, 0) << cand.method << " fits " << cand.bytes << " B: " << cand.why;
  // The bytes the policy predicts are what the method allocates.
  tools::BenchOptions bo;
  bo.width = kW;
  bo.height = kH;
  bo.frames = 1;
  bo.warmup = 0;
  bo.params = c.chosen.params;
  const auto r = tools::runMethod(ctx(), deep, c.chosen.method, bo, nullptr);
  EXPECT_NEAR(double(r.bytesHeld), double(c.chosen.bytes), 0.01 * double(c.chosen.bytes)) << c.line;
  // The frame builder on the same (all transparent) scene: peeling is its frame, the
  // reference's composite.
  passes::FrameOptions o;
  o.width = kW;
  o.height = kH;
  o.costModel = &m;
  o.memoryBudget = budget;
  o.drawOrder = shuffled(deep.objects.size(), 5);
  passes::Frame f(ctx(), deep, o);
  EXPECT_EQ(f.plan().transparentMethod, c.chosen.method) << f.plan().summary();
  f.run();
  passes::SceneGpu all(ctx(), deep, kW, kH, o.drawOrder);
  EXPECT_LE(maxDiff(f.image(), passes::captureReference(ctx(), all).transparency), 1);
  // Peeling loses coplanar fragments: on a coplanar scene the same budget is refused, with
  // the reason named, rather than met by peeling.
  const Scene cop = builtinScene("synthetic?n=24&cp=0.5&dup=2", float(kW) / kH);
  try {
    const auto bad = passes::chooseMethodFor(ctx(), cop, kW, kH, AccuracyRequirement{}, budget, m);
    ADD_FAILURE() << "a coplanar scene met within a budget only peeling fits: " << bad.line;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("loses coplanar fragments"), std::string::npos) << e.what();
  }
  // k-nearest needs lists: never peeling.
  AccuracyRequirement k4;
  k4.kind = AccuracyRequirement::Kind::KNearest;
  k4.k = 4;
  const auto kn = passes::chooseMethodFor(ctx(), deep, kW, kH, k4, 0, m);
  EXPECT_TRUE(kn.chosen.method != "f2b" && kn.chosen.method != "dual") << kn.line;
  // With opaque objects the frame tests the transparent ones against their depth, which the
  // peeling passes do not: the mixed scene under a tight budget never takes peeling.
  passes::FrameOptions mo;
  mo.width = kW;
  mo.height = kH;
  mo.costModel = &m;
  passes::Frame mf(ctx(), mixed(), mo);
  for (const auto& cand : mf.plan().choice->considered)
    EXPECT_TRUE(cand.method != "f2b" && cand.method != "dual") << cand.method;
}

TEST_F(FrameTest, AdoptsAnExternalDevice) {
  // The application's instance, device and queue (here the fixture's): strata renders with
  // them and destroys neither; validation messages reach the application's messenger (the
  // fixture's, which fails the test on any).
  gpu::ExternalDevice e;
  e.instance = ctx().instance();
  e.physicalDevice = ctx().physicalDevice();
  e.device = ctx().device();
  e.queue = ctx().queue();
  e.queueFamily = ctx().queueFamily();
  e.enabled.int64BufferAtomics = ctx().features().int64BufferAtomics;
  e.enabled.fragmentShaderInterlock = ctx().features().fragmentShaderInterlock;
  e.enabled.conditionalRendering = ctx().features().conditionalRendering;
  e.enabled.float32BufferAtomics = ctx().features().float32BufferAtomics;
  e.enabled.occlusionQueryPrecise = ctx().features().occlusionQueryPrecise;
  e.enabled.shaderClock = ctx().features().shaderClock;
  const Scene s = mixed();
  passes::FrameOptions o;
  o.width = kW;
  o.height = kH;
  o.method = "ab_linked";
  ImageRGBA8 viaAdopted;
  {
    gpu::Context adopted(e);
    EXPECT_TRUE(adopted.adopted());
    EXPECT_EQ(adopted.deviceName(), ctx().deviceName());
    passes::Frame f(adopted, s, o);
    f.run();
    viaAdopted = f.image();
  }
  // The device outlived the adopted context: the fixture's still renders the same frame.
  passes::Frame f(ctx(), s, o);
  f.run();
  EXPECT_EQ(viaAdopted.pixels, f.image().pixels);
  gpu::ExternalDevice missing = e;
  missing.queue = VK_NULL_HANDLE;
  EXPECT_THROW(gpu::Context{missing}, Error);
}
