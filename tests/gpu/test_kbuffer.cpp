// The k-buffer family against the reference's k nearest on lavapipe, validation on.
// lavapipe never runs two fragments of one pixel at once (LAVAPIPE.md), so these tests prove
// the insertion, culling, ordering and storage logic; the lock itself was checked by reading
// (shaders/kbuffer/kplus_store.glsl) and shares all code with the interlock path.
#include <algorithm>
#include <numeric>
#include <random>

#include "bench.h"
#include "gpu_test.h"
#include "reference/reference.h"
#include "scene/generators.h"
#include "test_scenes.h"

#include <glm/gtc/matrix_transform.hpp>

using namespace strata;
using strata::testing::GpuTest;
using strata::testing::shuffledTriangles;

namespace {

constexpr uint32_t kW = 96, kH = 72;

tools::BenchOptions options(uint32_t k) {
  tools::BenchOptions o;
  o.width = kW;
  o.height = kH;
  o.frames = 1;
  o.warmup = 0;
  o.params.k = k;
  o.params.slots = 64;
  o.params.poolPerPixel = 32;
  return o;
}

// Two exact copies of every object: fragments at identical depth (coplanar across draws).
Scene doubled(Scene s) {
  const size_t n = s.objects.size();
  for (size_t i = 0; i < n; ++i) {
    SceneObject copy = s.objects[i];
    copy.name += "_copy";
    copy.color = glm::vec4(1.0f - glm::vec3(copy.color), copy.color.a);
    s.objects.push_back(copy);
  }
  return s;
}

const char* const kExactK[] = {"kplus_array", "kplus_heap", "kplus_sb", "kb_ab_fixed", "kb_ab_linked", "kb_ab_sbuffer"};

}  // namespace

using KBuffer = GpuTest;

TEST_F(KBuffer, KNearestAreExactForEveryKWithShuffledOrdersAndTies) {
  for (const char* sceneName : {"default", "cubes"}) {
    const bool full = std::string(sceneName) == "default";
    const Scene scene = doubled(shuffledTriangles(builtinScene(sceneName), 77));
    std::vector<uint32_t> order(scene.objects.size());
    std::iota(order.begin(), order.end(), 0u);
    std::shuffle(order.begin(), order.end(), std::mt19937_64(5));
    passes::SceneGpu sg(ctx(), scene, kW, kH, order);
    const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
    if (full) ASSERT_GT(ref.maxPerPixel, 17u) << "the doubled scene should exceed k = 17 somewhere";
    const std::vector<uint32_t> ks = full ? std::vector<uint32_t>{1, 2, 16, 17, 32, 64} : std::vector<uint32_t>{3, 17};
    for (uint32_t k : ks) {
      for (const char* m : kExactK) {
        const tools::MethodResult r = tools::runMethodOn(ctx(), sg, m, options(k), &ref);
        ASSERT_TRUE(r.supported) << m << ": " << r.skipReason;
        EXPECT_EQ(r.accuracy.exactPixels, r.accuracy.pixels) << m << " k=" << k << " on " << sceneName;
        EXPECT_EQ(r.accuracy.captured, r.accuracy.expected) << m << " k=" << k;
        EXPECT_EQ(r.accuracy.geometryOverflow, 0u) << m << " k=" << k;
        EXPECT_LE(r.accuracy.transparencyError.maxChannelDifference, 1) << m << " k=" << k;
      }
    }
  }
}

TEST_F(KBuffer, KOneIsTheZBufferAndLargeKIsTheABuffer) {
  const Scene scene = shuffledTriangles(builtinScene("default"), 8);
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  // k = 1 (7.1.4): the nearest layer's colour equals the Z-buffer's image.
  tools::BenchOptions o = options(1);
  o.params.effect = "layer";
  o.params.layer = 0;
  const tools::MethodResult zb = tools::runMethodOn(ctx(), sg, "zbuffer", options(1));
  for (const char* m : {"kplus_array", "kplus_heap", "kplus_sb"}) {
    const tools::MethodResult r = tools::runMethodOn(ctx(), sg, m, o);
    const ImageCompareResult cmp = compareImages(r.frame, zb.frame, {1, 0.0});
    EXPECT_TRUE(cmp.passed) << m << ": " << cmp.summary();
  }
  // k >= max f(p): every pixel's full list, as the A-buffer holds it.
  const uint32_t k = ref.maxPerPixel;
  for (const char* m : {"kplus_array", "kplus_heap", "kplus_sb"}) {
    const tools::MethodResult r = tools::runMethodOn(ctx(), sg, m, options(k), &ref);
    EXPECT_EQ(r.accuracy.exactPixels, r.accuracy.pixels) << m;
    EXPECT_EQ(r.accuracy.captured, ref.total()) << m;
  }
}

TEST_F(KBuffer, ManyLayersAtRandomArrivalStayExactWithTheHeap) {
  // The synthetic scene of 7.2: n = 4k fragments per covered pixel in random order.
  const Scene scene = makeSyntheticScene(96, 0.5f, float(kW) / float(kH), 11);
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  ASSERT_EQ(ref.maxPerPixel, 96u);
  for (const char* m : {"kplus_array", "kplus_heap", "kplus_sb"}) {
    const tools::MethodResult r = tools::runMethodOn(ctx(), sg, m, options(24), &ref);
    EXPECT_EQ(r.accuracy.exactPixels, r.accuracy.pixels) << m;
  }
}

TEST_F(KBuffer, MultiDepthTestLosesCloseDepthsTheKPlusBufferKeeps) {
  // Two quads crossing at a very shallow angle near the near plane: along the crossing their
  // depths differ by less than KB-MDT's 24-bit quantum but by many float ULPs, so KB-MDT
  // orders them by primitive id there while the reference (and the k+-buffer) by depth.
  Scene scene;
  scene.source = "<test:crossing quads>";
  scene.meshes.push_back(makeQuad());
  const glm::mat4 flat = glm::scale(glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -1.1f)), glm::vec3(0.5f));
  const glm::mat4 tilted = glm::rotate(flat, 4e-7f, glm::vec3(0, 1, 0));
  // The tilted quad is drawn first (lower primitive ids): where the two depths quantize to
  // one key but the flat quad is nearer, KB-MDT's selection of the k = 1 nearest keeps the
  // tilted one (its resolve sorts by the full depth, so only the selection is wrong).
  scene.objects.push_back(SceneObject{"tilted", 0, tilted, {0.2f, 0.4f, 0.8f, 0.5f}});
  scene.objects.push_back(SceneObject{"flat", 0, flat, {0.8f, 0.4f, 0.2f, 0.5f}});
  scene.camera.eye = {0, 0, 0};
  scene.camera.target = {0, 0, -1};
  scene.camera.nearPlane = 1.0f;
  scene.camera.farPlane = 20.0f;
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  ASSERT_EQ(ref.maxPerPixel, 2u);
  const tools::MethodResult mdt = tools::runMethodOn(ctx(), sg, "kb_mdt", options(1), &ref);
  const tools::MethodResult kplus = tools::runMethodOn(ctx(), sg, "kplus_array", options(1), &ref);
  EXPECT_EQ(kplus.accuracy.exactPixels, kplus.accuracy.pixels);
  EXPECT_LT(mdt.accuracy.exactPixels, mdt.accuracy.pixels) << "KB-MDT kept an order finer than its 24-bit depth";
  EXPECT_GT(mdt.accuracy.exactPixels, mdt.accuracy.pixels / 2) << "only the band along the crossing should be wrong";
}

TEST_F(KBuffer, InterlockVariantsNeedTheFeatureByName) {
  const Scene scene = builtinScene("cubes");
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  for (const char* m : {"kplus_array_il", "kplus_heap_il"}) {
    const tools::MethodResult r = tools::runMethodOn(ctx(), sg, m, options(4), &ref);
    if (!ctx().features().fragmentShaderInterlock) {
      EXPECT_FALSE(r.supported);
      EXPECT_EQ(r.skipReason, "needs fragmentShaderPixelInterlock");
    } else {
      EXPECT_EQ(r.accuracy.exactPixels, r.accuracy.pixels) << m;
    }
  }
}
