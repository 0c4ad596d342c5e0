// Depth peeling against the exact reference on lavapipe, validation on: f2b peels every
// layer in order, stops on the GPU (conditional rendering) one pass after the deepest layer,
// misses exactly the fragments that share a depth with another, and reports its bound.
#include <algorithm>
#include <numeric>
#include <random>

#include "bench.h"
#include "gpu_test.h"
#include "reference/reference.h"
#include "test_scenes.h"

using namespace strata;
using strata::testing::GpuTest;
using strata::testing::shuffledTriangles;

namespace {

constexpr uint32_t kW = 96, kH = 72;

// What f2b can peel: one fragment per distinct depth of a pixel.
struct DistinctDepths {
  uint64_t total = 0, pixelsWithoutTies = 0;
  uint32_t maxPerPixel = 0;
};
DistinctDepths distinctDepths(const passes::ReferenceFrame& ref) {
  DistinctDepths d;
  for (uint32_t p = 0; p < ref.width * ref.height; ++p) {
    uint32_t n = 0;
    for (uint32_t i = 0; i < ref.count(p); ++i)
      if (i == 0 || ref.fragments[ref.begin[p] + i][0] != ref.fragments[ref.begin[p] + i - 1][0]) ++n;
    d.total += n;
    d.pixelsWithoutTies += n == ref.count(p) ? 1 : 0;
    d.maxPerPixel = std::max(d.maxPerPixel, n);
  }
  return d;
}

tools::BenchOptions options(uint32_t maxPasses = 64) {
  tools::BenchOptions o;
  o.width = kW;
  o.height = kH;
  o.frames = 1;
  o.warmup = 0;
  o.params.maxPasses = maxPasses;
  return o;
}

}  // namespace

using Peeling = GpuTest;

TEST_F(Peeling, F2bPeelsEveryLayerInOrderAndStopsOnePassAfterTheDeepest) {
  for (const char* name : {"default", "cubes"}) {
    const Scene scene = shuffledTriangles(builtinScene(name), 21);
    std::vector<uint32_t> order(scene.objects.size());
    std::iota(order.rbegin(), order.rend(), 0u);
    passes::SceneGpu sg(ctx(), scene, kW, kH, order);
    const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
    const DistinctDepths d = distinctDepths(ref);
    const tools::MethodResult r = tools::runMethodOn(ctx(), sg, "f2b", options(), &ref);
    // Exact wherever no two fragments of a pixel share a depth (the cubes' coplanar top and
    // bottom faces do in places).
    EXPECT_EQ(r.accuracy.exactPixels, d.pixelsWithoutTies) << name;
    EXPECT_EQ(r.accuracy.captured, d.total) << name;
    EXPECT_EQ(r.layersPeeled, d.maxPerPixel) << name;
    if (ctx().features().conditionalRendering)
      EXPECT_EQ(r.geometryPassesRun, d.maxPerPixel + 1) << name << ": the loop must end on the GPU";
  }
}

TEST_F(Peeling, F2bMissesExactlyTheFragmentsThatShareADepth) {
  // Every object twice, identical vertex streams: bit-identical depths (LAVAPIPE.md).
  Scene scene = builtinScene("cubes");
  const size_t n = scene.objects.size();
  for (size_t i = 0; i < n; ++i) scene.objects.push_back(scene.objects[i]);
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  const DistinctDepths d = distinctDepths(ref);
  const uint64_t distinct = d.total, pixelsWithoutTies = d.pixelsWithoutTies;
  ASSERT_LT(distinct * 3, ref.total() * 2) << "the copies should double most fragments";
  const tools::MethodResult r = tools::runMethodOn(ctx(), sg, "f2b", options(), &ref);
  EXPECT_EQ(r.accuracy.captured, distinct);
  EXPECT_EQ(r.accuracy.exactPixels, pixelsWithoutTies);
  EXPECT_NEAR(r.accuracy.hitRatio, double(distinct) / double(ref.total()), 1e-12);
}

TEST_F(Peeling, TheBoundOnPassesIsReportedAndItsLayersAreExact) {
  const Scene scene = builtinScene("quads");  // 16 layers
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  const uint32_t bound = 5;
  uint64_t kept = 0;
  for (uint32_t p = 0; p < kW * kH; ++p) kept += std::min(ref.count(p), bound);
  const tools::MethodResult r = tools::runMethodOn(ctx(), sg, "f2b", options(bound), &ref);
  EXPECT_EQ(r.geometryPassesRun, bound);
  EXPECT_EQ(r.layersPeeled, bound);
  EXPECT_EQ(r.accuracy.captured, kept);
  EXPECT_LT(r.accuracy.hitRatio, 1.0);
}
