// Depth peeling against the exact reference on lavapipe, validation on: f2b peels every
// layer in order, stops on the GPU (conditional rendering) one pass after the deepest layer,
// misses exactly the fragments that share a depth with another, and reports its bound.
#include <algorithm>
#include <numeric>
#include <random>

#include "bench.h"
#include "core/error.h"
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

// ---- The whole peeling family (thesis 2.4.2 and chapter 6) ----
namespace {

// Per pixel, the number of fragments at each distinct depth, front to back.
std::vector<std::vector<uint32_t>> layerProfile(const passes::ReferenceFrame& ref) {
  std::vector<std::vector<uint32_t>> out(ref.width * ref.height);
  for (uint32_t p = 0; p < ref.width * ref.height; ++p)
    for (uint32_t i = 0; i < ref.count(p); ++i) {
      const bool same = i > 0 && ref.fragments[ref.begin[p] + i][0] == ref.fragments[ref.begin[p] + i - 1][0];
      if (same)
        ++out[p].back();
      else
        out[p].push_back(1);
    }
  return out;
}

// DUAL-2P's iterations at one pixel, simulated on the layer counts: two fragments per end
// and iteration; an end with at most two left moves inwards; a lone end peels as the front.
uint32_t dual2pIterations(const std::vector<uint32_t>& c) {
  if (c.empty()) return 0;
  int fi = 0, bi = static_cast<int>(c.size()) - 1;
  int rf = static_cast<int>(c[fi]), rb = static_cast<int>(c[bi]);
  uint32_t it = 0;
  while (fi <= bi) {
    ++it;
    if (fi == bi) {
      if (rf <= 2) break;
      rf -= 2;
      continue;
    }
    const bool fDone = rf <= 2, bDone = rb <= 2, between = bi - fi >= 2;
    if (!fDone) rf -= 2;
    if (!bDone) rb -= 2;
    if (fDone && bDone) {
      if (!between) break;
      ++fi;
      --bi;
      rf = static_cast<int>(c[fi]);
      rb = static_cast<int>(c[bi]);
    } else if (fDone) {
      if (between) {
        ++fi;
        rf = static_cast<int>(c[fi]);
      } else {
        fi = bi;
        rf = rb;
      }
    } else if (bDone) {
      if (between) {
        --bi;
        rb = static_cast<int>(c[bi]);
      } else {
        bi = fi;
      }
    }
  }
  return it;
}

// The geometry passes each method must run on this reference (GPU-side termination).
uint32_t expectedPasses(const std::string& m, const passes::ReferenceFrame& ref) {
  uint32_t layers = 0, pairs = 0, halves = 0, dual2p = 0;
  for (const auto& c : layerProfile(ref)) {
    layers = std::max<uint32_t>(layers, static_cast<uint32_t>(c.size()));
    uint32_t s = 0;
    for (uint32_t n : c) s += (n + 1) / 2;
    pairs = std::max(pairs, s);
    halves = std::max<uint32_t>(halves, static_cast<uint32_t>((c.size() + 1) / 2));
    dual2p = std::max(dual2p, dual2pIterations(c));
  }
  if (m == "f2b") return layers + 1;
  if (m == "f2b_ll" || m == "f2b_fp" || m == "f2b_kb") return 2 * (layers + 1);
  if (m == "f2b_3p") return 3 * (pairs + 1);
  if (m == "f2b_2p") return 1 + 2 * pairs;
  if (m == "dual" || m == "dual_ll" || m == "dual_fp") return 1 + halves;
  if (m == "dual_2p") return 1 + 2 * dual2p;
  if (m == "bun") return 3;
  if (m == "bun_ll") return 2;
  return 0;
}

// Every object `copies` times: identical vertex streams (bit-identical depths), or with each
// triangle's vertices rotated (coplanar only mathematically: LAVAPIPE.md, a few ULP apart).
Scene withCopies(Scene s, uint32_t copies, bool rotated) {
  const size_t n = s.objects.size(), meshes = s.meshes.size();
  if (rotated)
    for (size_t i = 0; i < meshes; ++i) {
      Mesh m = s.meshes[i];
      for (size_t t = 0; t + 2 < m.indices.size(); t += 3)
        std::rotate(&m.indices[t], &m.indices[t + 1], &m.indices[t + 3]);
      s.meshes.push_back(m);
    }
  for (uint32_t c = 1; c < copies; ++c)
    for (size_t i = 0; i < n; ++i) {
      SceneObject o = s.objects[i];
      if (rotated && c % 2 == 1) o.mesh += static_cast<uint32_t>(meshes);
      s.objects.push_back(o);
    }
  return s;
}

tools::BenchOptions familyOptions() {
  tools::BenchOptions o = options();
  o.params.poolPerPixel = 96;  // the kept layers: every fragment of these small frames
  return o;
}

}  // namespace

TEST_F(Peeling, RobustMethodsCaptureEveryCoplanarFragmentInReferenceOrder) {
  const std::vector<std::pair<std::string, Scene>> scenes = {
      {"cubes x3 exact", withCopies(builtinScene("cubes"), 3, false)},
      {"default x2 exact, shuffled", shuffledTriangles(withCopies(builtinScene("default"), 2, false), 5)},
      {"cubes x2 rotated vertex order", withCopies(builtinScene("cubes"), 2, true)},
      {"builtin coplanar (3 exact spheres)", builtinScene("coplanar")},
      {"builtin coplanar?mode=reordered", builtinScene("coplanar?mode=reordered")},
      {"builtin threecubes", builtinScene("threecubes")}};
  for (const auto& [label, scene] : scenes) {
    passes::SceneGpu sg(ctx(), scene, kW, kH);
    const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
    ASSERT_GT(ref.total(), 0u);
    for (const char* m : {"f2b_2p", "f2b_3p", "dual_2p", "f2b_ll", "dual_ll", "bun_ll"}) {
      const tools::MethodResult r = tools::runMethodOn(ctx(), sg, m, familyOptions(), &ref);
      EXPECT_EQ(r.accuracy.captured, ref.total()) << m << " on " << label;
      EXPECT_EQ(r.accuracy.hitRatio, 1.0) << m << " on " << label;
      EXPECT_EQ(r.accuracy.exactPixels, r.accuracy.pixels)
          << m << " on " << label << ": lists differ from the reference";
      EXPECT_EQ(r.accuracy.geometryOverflow, 0u) << m << " on " << label;
      EXPECT_EQ(r.pixelsLeftAtBound, 0u) << m << " on " << label;
    }
  }
}

TEST_F(Peeling, F2bAndDualKeepOneFragmentPerDistinctDepth) {
  const Scene scene = withCopies(builtinScene("cubes"), 3, false);
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  const DistinctDepths d = distinctDepths(ref);
  ASSERT_LT(d.total * 2, ref.total()) << "three exact copies: most depths are shared";
  for (const char* m : {"f2b", "dual"}) {
    const tools::MethodResult r = tools::runMethodOn(ctx(), sg, m, familyOptions(), &ref);
    EXPECT_EQ(r.accuracy.captured, d.total) << m;
    EXPECT_EQ(r.accuracy.exactPixels, d.pixelsWithoutTies) << m;
  }
}

TEST_F(Peeling, FixedArraysKeepUpToTheirLengthAndCountTheRest) {
  const Scene scene = withCopies(builtinScene("cubes"), 3, false);
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  const auto profile = layerProfile(ref);
  uint32_t widest = 0;
  for (const auto& c : profile)
    for (uint32_t n : c) widest = std::max(widest, n);
  ASSERT_GT(widest, 3u) << "the cubes share faces: more than three copies' worth at one depth";
  for (uint32_t slots : {2u, 3u, widest}) {
    tools::BenchOptions o = familyOptions();
    o.params.coplanarSlots = slots;
    uint64_t lost = 0;
    for (const auto& c : profile)
      for (uint32_t n : c) lost += n > slots ? n - slots : 0;
    for (const char* m : {"f2b_fp", "dual_fp", "f2b_kb"}) {
      const tools::MethodResult r = tools::runMethodOn(ctx(), sg, m, o, &ref);
      EXPECT_EQ(r.accuracy.geometryOverflow, lost) << m << " with " << slots << " slots";
      EXPECT_EQ(r.accuracy.captured, ref.total() - lost) << m << " with " << slots << " slots";
      if (lost == 0) EXPECT_EQ(r.accuracy.exactPixels, r.accuracy.pixels) << m << " with " << slots << " slots";
    }
  }
}

TEST_F(Peeling, PassCountsFollowTheDepthComplexityAndHalfOfItForDual) {
  if (!ctx().features().conditionalRendering) GTEST_SKIP() << "no conditional rendering: no GPU-side termination";
  const std::vector<std::pair<std::string, Scene>> scenes = {
      {"default", builtinScene("default")}, {"cubes x3 exact", withCopies(builtinScene("cubes"), 3, false)}};
  for (const auto& [label, scene] : scenes) {
    passes::SceneGpu sg(ctx(), scene, kW, kH);
    const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
    for (const char* m : {"f2b", "dual", "bun", "f2b_2p", "f2b_3p", "dual_2p", "f2b_ll", "dual_ll", "bun_ll", "f2b_fp",
                          "dual_fp", "f2b_kb"}) {
      const tools::MethodResult r = tools::runMethodOn(ctx(), sg, m, familyOptions(), &ref);
      EXPECT_EQ(r.geometryPassesRun, expectedPasses(m, ref)) << m << " on " << label;
    }
  }
}

TEST_F(Peeling, BunKeepsTwoPerBucketAndCountsTheRest) {
  const Scene scene = builtinScene("quads");  // 16 layers
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  tools::BenchOptions o = familyOptions();
  o.params.buckets = 2;
  const tools::MethodResult r = tools::runMethodOn(ctx(), sg, "bun", o, &ref);
  EXPECT_EQ(r.accuracy.captured + r.accuracy.geometryOverflow, ref.total()) << "every fragment kept or counted";
  EXPECT_GT(r.accuracy.geometryOverflow, 0u);
  uint64_t most = 0;
  for (uint32_t p = 0; p < kW * kH; ++p) most += std::min(ref.count(p), 4u);
  EXPECT_LE(r.accuracy.captured, most) << "two buckets keep at most four per pixel";

  // With its default 8 buckets: a pixel's nearest and farthest fragment open the first and
  // the last bucket, so every pixel with at most two fragments (at distinct depths) is exact.
  for (const char* name : {"default", "quads", "threecubes"}) {
    passes::SceneGpu s2(ctx(), builtinScene(name), kW, kH);
    const passes::ReferenceFrame ref2 = passes::captureReference(ctx(), s2);
    uint64_t easy = 0;
    const auto profile = layerProfile(ref2);
    for (uint32_t p = 0; p < kW * kH; ++p) easy += ref2.count(p) <= 2 && profile[p].size() == ref2.count(p) ? 1 : 0;
    const tools::MethodResult r2 = tools::runMethodOn(ctx(), s2, "bun", familyOptions(), &ref2);
    EXPECT_GE(r2.accuracy.exactPixels, easy) << name;
    EXPECT_EQ(r2.accuracy.captured + r2.accuracy.geometryOverflow, ref2.total()) << name;
    EXPECT_GT(r2.accuracy.hitRatio, 0.7) << name << ": 16 slots per pixel on at most 16 layers";
  }
}

TEST_F(Peeling, TheBoundIsReportedForEveryLoopingVariant) {
  const Scene scene = builtinScene("quads");
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  for (const char* m : {"dual_2p", "f2b_ll", "f2b_2p", "dual"}) {
    tools::BenchOptions o = familyOptions();
    o.params.maxPasses = 5;
    const tools::MethodResult r = tools::runMethodOn(ctx(), sg, m, o, &ref);
    EXPECT_GT(r.pixelsLeftAtBound, 0u) << m;
    EXPECT_LE(r.geometryPassesRun, 5u) << m;
    EXPECT_LT(r.accuracy.hitRatio, 1.0) << m;
  }
}

TEST_F(Peeling, CullingSkipsCompletelyPeeledObjectsAndChangesNoFragment) {
  if (!ctx().features().conditionalRendering) GTEST_SKIP() << "culling needs conditional rendering";
  const Scene scene = builtinScene("peelstack?front=2&layers=6&slices=24");
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  for (const char* m : {"f2b", "f2b_3p", "f2b_ll", "f2b_fp", "f2b_kb"}) {
    tools::BenchOptions o = familyOptions();
    const tools::MethodResult off = tools::runMethodOn(ctx(), sg, m, o, &ref);
    o.params.culling = true;
    const tools::MethodResult on = tools::runMethodOn(ctx(), sg, m, o, &ref);
    EXPECT_EQ(off.culledObjectIterations, 0u) << m;
    EXPECT_GT(on.culledObjectIterations, 0u) << m << ": the spheres are peeled after three layers";
    EXPECT_EQ(on.accuracy.captured, ref.total()) << m;
    EXPECT_EQ(on.accuracy.exactPixels, on.accuracy.pixels) << m;
    EXPECT_EQ(on.geometryPassesRun, off.geometryPassesRun) << m;
  }
  tools::BenchOptions o = familyOptions();
  o.params.culling = true;
  const tools::MethodResult r = tools::runMethodOn(ctx(), sg, "dual", o, &ref);
  EXPECT_FALSE(r.supported);
  EXPECT_NE(r.skipReason.find("culling"), std::string::npos) << r.skipReason;
}

TEST_F(Peeling, CompositingPassByPassEqualsTheReferenceTransparency) {
  // --peel-composite: no layers kept, transparency accumulated in the steps (front "under",
  // back "over" for DUAL). Every fragment composited; the image equals the reference's where
  // the composite order is the reference order: always without coplanarity, and for the
  // variants that take a whole coplanar layer per iteration (they sort it by primitive id).
  // The 2P variants composite a coplanar layer two ids at a time from the outside in.
  const std::vector<std::pair<std::string, Scene>> scenes = {
      {"default, shuffled", shuffledTriangles(builtinScene("default"), 3)},
      {"cubes x3 exact", withCopies(builtinScene("cubes"), 3, false)}};
  for (const auto& [label, scene] : scenes) {
    passes::SceneGpu sg(ctx(), scene, kW, kH);
    const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
    const bool coplanar = label != "default, shuffled";
    for (const char* m :
         {"f2b", "dual", "f2b_2p", "f2b_3p", "dual_2p", "f2b_ll", "dual_ll", "f2b_fp", "dual_fp", "f2b_kb"}) {
      tools::BenchOptions o = familyOptions();
      o.params.peelComposite = true;
      o.params.coplanarSlots = 8;
      const tools::MethodResult r = tools::runMethodOn(ctx(), sg, m, o, &ref);
      const std::string name = m;
      const bool robust = name != "f2b" && name != "dual";
      const bool wholeLayer = name != "f2b_2p" && name != "f2b_3p" && name != "dual_2p";
      EXPECT_FALSE(r.accuracy.listsCompared) << m;
      if (robust) EXPECT_EQ(r.accuracy.captured, ref.total()) << m << " on " << label;
      if (!coplanar || (robust && wholeLayer))
        EXPECT_EQ(r.accuracy.transparencyError.maxChannelDifference, 0) << m << " on " << label;
    }
  }
  tools::BenchOptions o = familyOptions();
  o.params.peelComposite = true;
  passes::SceneGpu sg(ctx(), builtinScene("default"), kW, kH);
  EXPECT_THROW(tools::runMethodOn(ctx(), sg, "bun_ll", o, nullptr), strata::InputError);
  o.params.effect = "heat";
  EXPECT_THROW(tools::runMethodOn(ctx(), sg, "f2b", o, nullptr), strata::InputError);
}
