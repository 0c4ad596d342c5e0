// The A-buffer family against the exact reference on lavapipe, validation on: bit-exact
// lists where a method has room, exact overflow counts where it has not, draw order and
// primitive order shuffled so the sort is proven (LAVAPIPE.md: arrival order is submission
// order on lavapipe).
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "bench.h"
#include "common/fragment_capture.h"
#include "core/error.h"
#include "gpu_test.h"
#include "reference/reference.h"
#include "scene/generators.h"
#include "test_scenes.h"

using namespace strata;
using strata::testing::GpuTest;
using strata::testing::shuffledTriangles;

namespace {

constexpr uint32_t kW = 128, kH = 96;

tools::BenchOptions options(uint32_t slots = 16, uint32_t pool = 8, uint32_t maxResolve = 256) {
  tools::BenchOptions o;
  o.width = kW;
  o.height = kH;
  o.frames = 1;
  o.warmup = 0;
  o.params.slots = slots;
  o.params.poolPerPixel = pool;
  o.params.maxResolve = maxResolve;
  return o;
}

const char* const kMethods[] = {"ab_fixed", "ab_linked", "ab_prefix", "sbuffer"};

}  // namespace

using ABuffer = GpuTest;

TEST_F(ABuffer, ReferenceMatchesTheOcclusionQueryAndTheAnalyticQuads) {
  // 16 parallel quads: every covered pixel holds one fragment per quad that covers it, in
  // quad order (quad i is triangles 2i and 2i+1 of the one draw: ids 2i+1, 2i+2).
  const Scene scene = builtinScene("quads");
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  EXPECT_EQ(ref.total(), ref.generated);
  EXPECT_EQ(ref.maxPerPixel, 16u);
  uint64_t full = 0;
  for (uint32_t p = 0; p < kW * kH; ++p) {
    const uint32_t n = ref.count(p);
    for (uint32_t i = 0; i < n; ++i) {
      const auto& f = ref.fragments[ref.begin[p] + i];
      // Farther quads project inside nearer ones, so the k-th fragment is quad k's.
      ASSERT_EQ((f[2] - 1) / 2, i) << "pixel " << p;
      if (i > 0) ASSERT_GT(f[0], ref.fragments[ref.begin[p] + i - 1][0]);
    }
    full += n == 16 ? 1 : 0;
  }
  EXPECT_GT(full, 1000u);
}

TEST_F(ABuffer, EveryMethodEqualsTheReferenceBitForBitWithShuffledOrders) {
  for (const char* sceneName : {"default", "cubes", "quads"}) {
    const Scene base = builtinScene(sceneName);
    const Scene scene = shuffledTriangles(base, 1234);
    std::vector<uint32_t> order(scene.objects.size());
    std::iota(order.begin(), order.end(), 0u);
    std::reverse(order.begin(), order.end());
    // The reference and the methods see the same upload (draw order reversed).
    passes::SceneGpu sg(ctx(), scene, kW, kH, order);
    const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
    ASSERT_GT(ref.total(), 0u);
    for (const char* m : kMethods) {
      tools::BenchOptions o = options(ref.maxPerPixel, (ref.total() + kW * kH - 1) / (kW * kH) + 1);
      const tools::MethodResult r = tools::runMethodOn(ctx(), sg, m, o, &ref);
      const auto& a = r.accuracy;
      EXPECT_EQ(a.exactPixels, a.pixels) << m << " on " << sceneName;
      EXPECT_EQ(a.captured, ref.total()) << m << " on " << sceneName;
      EXPECT_EQ(a.geometryOverflow, 0u) << m;
      EXPECT_EQ(a.resolveOverflow, 0u) << m;
      EXPECT_LE(a.transparencyError.maxChannelDifference, 1)
          << m << " on " << sceneName << ": " << a.transparencyError.summary();
    }
  }
}

TEST_F(ABuffer, FixedSlotsCountEveryFragmentThatDidNotFit) {
  const Scene scene = builtinScene("quads");
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  const uint32_t slots = 5;
  uint64_t expectedOverflow = 0, kept = 0, exact = 0;
  for (uint32_t p = 0; p < kW * kH; ++p) {
    const uint32_t n = ref.count(p);
    expectedOverflow += n > slots ? n - slots : 0;
    kept += std::min(n, slots);
    exact += n <= slots ? 1 : 0;
  }
  ASSERT_GT(expectedOverflow, 0u);
  const tools::MethodResult r = tools::runMethodOn(ctx(), sg, "ab_fixed", options(slots), &ref);
  EXPECT_EQ(r.accuracy.geometryOverflow, expectedOverflow);
  EXPECT_EQ(r.accuracy.captured, kept);
  // Which fragments a full pixel keeps depends on arrival order, so only the pixels that fit
  // are guaranteed exact.
  EXPECT_GE(r.accuracy.exactPixels, exact);
  EXPECT_NEAR(r.accuracy.hitRatio, double(kept) / double(ref.total()), 1e-12);
}

TEST_F(ABuffer, FullLinkedPoolIsCountedExactly) {
  const Scene scene = builtinScene("quads");
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  const uint64_t capacity = uint64_t(kW) * kH * 1;  // pool for one fragment per pixel
  ASSERT_GT(ref.total(), capacity);
  const tools::MethodResult r = tools::runMethodOn(ctx(), sg, "ab_linked", options(16, 1), &ref);
  EXPECT_EQ(r.accuracy.geometryOverflow, ref.total() - capacity);
  EXPECT_EQ(r.accuracy.captured, capacity);
}

TEST_F(ABuffer, ResolveCountsWhatItCannotSort) {
  const Scene scene = builtinScene("quads");
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  const uint32_t maxResolve = 6;
  uint64_t expected = 0;
  for (uint32_t p = 0; p < kW * kH; ++p) expected += ref.count(p) > maxResolve ? ref.count(p) - maxResolve : 0;
  for (const char* m : {"ab_prefix", "sbuffer"}) {
    const tools::MethodResult r = tools::runMethodOn(ctx(), sg, m, options(16, 8, maxResolve), &ref);
    EXPECT_EQ(r.accuracy.resolveOverflow, expected) << m;
    EXPECT_EQ(r.accuracy.geometryOverflow, 0u) << m;
    EXPECT_EQ(r.accuracy.captured, ref.total() - expected) << m;
  }
}

TEST_F(ABuffer, SBufferIsExactForAnyCounterCount) {
  const Scene scene = shuffledTriangles(builtinScene("default"), 99);
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  for (uint32_t s : {1u, 2u, 3u, 30u, 257u}) {
    tools::BenchOptions o = options();
    o.params.counters = s;
    const tools::MethodResult r = tools::runMethodOn(ctx(), sg, "sbuffer", o, &ref);
    EXPECT_EQ(r.accuracy.exactPixels, r.accuracy.pixels) << "S = " << s;
    EXPECT_EQ(r.accuracy.geometryOverflow, 0u) << "S = " << s;
  }
}

// The tile hash of the S-buffer (sbuffer_hash.glsl) beside eq. 5.1: exact for tiles that
// do not divide the frame (edge tiles narrower and shorter), for one counter and many, and
// one word per pixel less than eq. 5.1's layout.
TEST_F(ABuffer, SBufferTileHashIsExactForAnyTileAndCounterCount) {
  const Scene scene = shuffledTriangles(builtinScene("default"), 7);
  constexpr uint32_t w = 61, h = 37;  // prime sizes: every tile size leaves partial tiles
  passes::SceneGpu sg(ctx(), scene, w, h);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  ASSERT_GT(ref.maxPerPixel, 2u);
  tools::BenchOptions o = options();
  o.width = w;
  o.height = h;
  o.params.counters = 30;
  const tools::MethodResult eq51 = tools::runMethodOn(ctx(), sg, "sbuffer_eq51", o, &ref);
  EXPECT_EQ(eq51.accuracy.exactPixels, eq51.accuracy.pixels);
  for (uint32_t tile : {1u, 3u, 8u, 64u})
    for (uint32_t s : {1u, 2u, 30u}) {
      o.params.counterTile = tile;
      o.params.counters = s;
      const tools::MethodResult r = tools::runMethodOn(ctx(), sg, "sbuffer", o, &ref);
      EXPECT_EQ(r.accuracy.exactPixels, r.accuracy.pixels) << "tile " << tile << ", S = " << s;
      EXPECT_EQ(r.accuracy.geometryOverflow, 0u) << "tile " << tile << ", S = " << s;
      EXPECT_EQ(r.accuracy.resolveOverflow, 0u) << "tile " << tile << ", S = " << s;
      if (tile == 8u && s == 30u) {
        const uint64_t tiles = ((w + 7) / 8) * ((h + 7) / 8);
        EXPECT_EQ(eq51.bytesHeld - r.bytesHeld, uint64_t(w) * h * 4 - tiles * 4);
      }
    }
}

TEST_F(ABuffer, HeavyPixelsAreSortedWithTheHeapPath) {
  // 200 quads: lists far above the insertion-sort threshold, still exact.
  Scene scene;
  scene.source = "<test:200 quads>";
  scene.meshes.push_back(makeParallelQuads(200, 0.01f));
  scene.objects.push_back(SceneObject{"quads", 0, glm::mat4(1.0f), {0.9f, 0.9f, 0.9f, 0.05f}});
  scene.camera.eye = {0, 0, 4};
  scene.camera.nearPlane = 0.5f;
  scene = shuffledTriangles(scene, 5);
  passes::SceneGpu sg(ctx(), scene, 64, 48);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  ASSERT_EQ(ref.maxPerPixel, 200u);
  tools::BenchOptions o = options();
  o.width = 64;
  o.height = 48;
  const tools::MethodResult r = tools::runMethodOn(ctx(), sg, "ab_prefix", o, &ref);
  EXPECT_EQ(r.accuracy.exactPixels, r.accuracy.pixels);
  EXPECT_LE(r.accuracy.transparencyError.maxChannelDifference, 1);
}

namespace {
// `quads` parallel quads 2e-5 apart (a few ulps of depth each) and each one twice (exact
// ties, ordered by primitive id), in shuffled order: every node-sorting capture must equal the
// reference, lists of 2 x quads fragments.
void expectNearTiesExact(gpu::Context& ctx, uint32_t quads, uint64_t seed) {
  Scene scene;
  scene.source = "<test:near-tie quads>";
  scene.meshes.push_back(makeParallelQuads(quads, 2e-5f));
  scene.objects.push_back(SceneObject{"quads", 0, glm::mat4(1.0f), {0.9f, 0.5f, 0.2f, 0.1f}});
  scene.objects.push_back(SceneObject{"twins", 0, glm::mat4(1.0f), {0.2f, 0.5f, 0.9f, 0.1f}});
  scene.camera.eye = {0, 0, 4};
  scene.camera.nearPlane = 0.5f;
  scene = shuffledTriangles(scene, seed);
  passes::SceneGpu sg(ctx, scene, 64, 48);
  const passes::ReferenceFrame ref = passes::captureReference(ctx, sg);
  const uint32_t depth = 2 * quads;
  ASSERT_EQ(ref.maxPerPixel, depth);
  for (const char* m : {"ab_fixed", "ab_linked", "ab_prefix", "sbuffer", "kplus_array", "kplus_heap", "kb_ab_linked"}) {
    tools::BenchOptions o = options(depth, depth);
    o.width = 64;
    o.height = 48;
    o.params.k = depth;
    const tools::MethodResult r = tools::runMethodOn(ctx, sg, m, o, &ref);
    EXPECT_EQ(r.accuracy.exactPixels, r.accuracy.pixels) << m << " with lists of " << depth;
    EXPECT_LE(r.accuracy.transparencyError.maxChannelDifference, 1) << m << " with lists of " << depth;
  }
}
}  // namespace

TEST_F(ABuffer, NearTiesInTheSortKeysAreOrderedByTheFullDepthAndPrimitive) {
  // The resolve sorts 32-bit keys whose low bits are the fetch index (sort.glsl), so depths
  // closer than 2^8 ulps tie in the key and must be re-sorted from the capture. Lists of 48:
  // the heap sort's path.
  expectNearTiesExact(ctx(), 24, 11);
}

TEST_F(ABuffer, NearTiesInShortListsAreOrderedByTheFullDepthAndPrimitive) {
  // The same in lists of 24 (the insertion sort's path): the keys are inserted in draw order,
  // the linked list's from its end (sort.glsl), and the tie groups the insertion finds must be
  // the same either way.
  expectNearTiesExact(ctx(), 12, 13);
}

TEST_F(ABuffer, PrefixOffsetsOverMoreThanOneChunkOfBlocksAreExact) {
  // ab_prefix's scan (prefix_sum.comp): blocks of 1024 counts, the block totals scanned by one
  // workgroup in chunks of 1024. 1100 x 1000 pixels are 1075 blocks: two chunks, so the carry
  // between chunks is used. The reference (which shares the scan) checks its bins against a
  // CPU prefix sum and throws if they differ; ab_prefix must then equal it in every pixel.
  // Three quads over the whole frame and a triangle soup in front of them: every pixel's
  // count is at least 3, and the soup's make them differ.
  Scene scene;
  scene.source = "<test:full-frame quads and a soup>";
  scene.meshes.push_back(makeParallelQuads(3, 0.1f));
  scene.meshes.push_back(makeTriangleSoup(3000, 0.4f, 7));
  scene.objects.push_back(
      SceneObject{"quads", 0, glm::scale(glm::mat4(1.0f), glm::vec3(20.0f, 20.0f, 1.0f)), {0.9f, 0.5f, 0.2f, 0.3f}});
  scene.objects.push_back(SceneObject{"soup", 1, glm::mat4(1.0f), {0.2f, 0.5f, 0.9f, 0.3f}});
  scene.camera.eye = {0, 0, 4};
  scene.camera.nearPlane = 0.5f;
  constexpr uint32_t w = 1100, h = 1000;
  passes::SceneGpu sg(ctx(), scene, w, h);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  // Fragments in every pixel of the second chunk's blocks (pixels from 1024 x 1024 on), so a
  // wrong carry between the chunks moves their lists.
  for (uint32_t p = 1024u * 1024u; p < w * h; ++p) ASSERT_GE(ref.count(p), 3u) << "pixel " << p;
  tools::BenchOptions o = options(ref.maxPerPixel);
  o.width = w;
  o.height = h;
  const tools::MethodResult r = tools::runMethodOn(ctx(), sg, "ab_prefix", o, &ref);
  EXPECT_EQ(r.accuracy.exactPixels, r.accuracy.pixels);
  EXPECT_EQ(r.accuracy.captured, ref.total());
  EXPECT_EQ(r.accuracy.geometryOverflow, 0u);
}

TEST_F(ABuffer, NodePoolsSplitAcrossBindingRangesStayExact) {
  // The same code path that binds pools over lavapipe's 128 MiB limit, with the range capped
  // at 160 KiB so a small frame spans all four ranges.
  const Scene scene = shuffledTriangles(builtinScene("quads"), 3);
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  constexpr uint64_t kRange = 160 * 1024;
  ASSERT_GT(ref.total() * 16, 3 * kRange);
  ASSERT_LT(ref.total() * 16, 4 * kRange);
  for (const char* m : {"ab_prefix", "sbuffer", "ab_linked"}) {
    tools::BenchOptions o = options(16, 3);
    o.params.bindingLimit = kRange;
    const tools::MethodResult r = tools::runMethodOn(ctx(), sg, m, o, &ref);
    if (std::string(m) == "ab_linked") {
      // A pool of 3 per pixel, short of the frame's fragments: the excess is counted.
      ASSERT_GT(ref.total(), kW * kH * 3u);
      EXPECT_EQ(r.accuracy.geometryOverflow, ref.total() - kW * kH * 3u);
      EXPECT_EQ(r.accuracy.captured, kW * kH * 3u);
      continue;
    }
    EXPECT_EQ(r.accuracy.exactPixels, r.accuracy.pixels) << m;
  }
  // More than four ranges is refused by name.
  tools::BenchOptions o = options();
  o.params.bindingLimit = 4096;
  EXPECT_THROW(tools::runMethodOn(ctx(), sg, "ab_prefix", o, &ref), DeviceLimitError);
}

TEST_F(ABuffer, ReferenceMatchesACpuRasterizationOfTheOverlappingCubes) {
  // A CPU computation of the same rasterization: every triangle projected in double
  // precision, pixel centres tested by edge functions. Pixels whose centre lies within
  // 1e-3 pixel of an edge (where the rasterizer's tie rule decides) are left out, and so are
  // orders between fragments whose depths differ by less than 1e-6.
  const Scene scene = builtinScene("cubes");
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  struct CpuFragment {
    double depth;
    uint32_t prim;
  };
  std::vector<std::vector<CpuFragment>> cpu(kW * kH);
  std::vector<bool> ambiguous(kW * kH, false);
  const glm::dmat4 vp(sg.viewProj());
  uint32_t prim = 0;
  for (const SceneObject& o : scene.objects) {
    const Mesh& m = scene.meshes[o.mesh];
    for (size_t t = 0; t < m.triangleCount(); ++t) {
      ++prim;
      glm::dvec3 s[3];
      for (int k = 0; k < 3; ++k) {
        const glm::dvec4 c =
            vp * glm::dmat4(o.transform) * glm::dvec4(glm::dvec3(m.positions[m.indices[3 * t + k]]), 1.0);
        s[k] = {(c.x / c.w * 0.5 + 0.5) * kW, (c.y / c.w * 0.5 + 0.5) * kH, c.z / c.w};
      }
      const double area = (s[1].x - s[0].x) * (s[2].y - s[0].y) - (s[2].x - s[0].x) * (s[1].y - s[0].y);
      if (std::abs(area) < 1e-12) continue;
      for (uint32_t y = 0; y < kH; ++y)
        for (uint32_t x = 0; x < kW; ++x) {
          const glm::dvec2 pc(x + 0.5, y + 0.5);
          double e[3], dist = 1e9;
          for (int k = 0; k < 3; ++k) {
            const glm::dvec3 &a = s[k], &b = s[(k + 1) % 3];
            e[k] = (b.x - a.x) * (pc.y - a.y) - (b.y - a.y) * (pc.x - a.x);
            dist = std::min(dist, std::abs(e[k]) / std::hypot(b.x - a.x, b.y - a.y));
          }
          const bool inside = (e[0] >= 0 && e[1] >= 0 && e[2] >= 0) || (e[0] <= 0 && e[1] <= 0 && e[2] <= 0);
          if (dist < 1e-3) ambiguous[y * kW + x] = true;
          if (!inside) continue;
          // Barycentric weights of the centre: e[k] is opposite vertex (k + 2) % 3.
          const double w0 = e[1] / area, w1 = e[2] / area, w2 = e[0] / area;
          cpu[y * kW + x].push_back({w0 * s[0].z + w1 * s[1].z + w2 * s[2].z, prim});
        }
    }
  }
  uint64_t checked = 0, layered = 0;
  for (uint32_t p = 0; p < kW * kH; ++p) {
    if (ambiguous[p]) continue;
    auto& c = cpu[p];
    ASSERT_EQ(c.size(), ref.count(p)) << "pixel " << p % kW << "," << p / kW;
    std::sort(c.begin(), c.end(), [](const CpuFragment& a, const CpuFragment& b) { return a.depth < b.depth; });
    for (uint32_t i = 0; i < c.size(); ++i) {
      const uint32_t gpuPrim = ref.fragments[ref.begin[p] + i][2];
      const bool tie =
          (i > 0 && c[i].depth - c[i - 1].depth < 1e-6) || (i + 1 < c.size() && c[i + 1].depth - c[i].depth < 1e-6);
      if (!tie) EXPECT_EQ(gpuPrim, c[i].prim) << "pixel " << p % kW << "," << p / kW << " layer " << i;
    }
    ++checked;
    layered += c.size() > 1 ? 1 : 0;
  }
  EXPECT_GT(checked, uint64_t(kW) * kH * 9 / 10);
  EXPECT_GT(layered, 1000u);
}
