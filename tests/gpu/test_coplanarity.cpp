// Coplanarity, shown and measured (thesis 6.5, Fig. 6.9) on lavapipe, validation on: the
// detector effect's per-pixel counts equal the CPU count from the exact reference for every
// A-buffer, Cp is 0 where no two fragments of a pixel share a depth and as built where they
// do, and copies that are coplanar only mathematically land a few ULP apart (LAVAPIPE.md).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numeric>

#include "bench.h"
#include "gpu_test.h"
#include "reference/reference.h"
#include "test_scenes.h"

using namespace strata;
using strata::testing::GpuTest;
using strata::testing::shuffledTriangles;

namespace {

constexpr uint32_t kW = 128, kH = 96;

tools::BenchOptions detectorOptions(uint32_t maxPerPixel, uint64_t total) {
  tools::BenchOptions o;
  o.width = kW;
  o.height = kH;
  o.frames = 1;
  o.warmup = 0;
  o.params.slots = std::max(maxPerPixel, 1u);
  o.params.poolPerPixel = static_cast<uint32_t>((total + kW * kH - 1) / (kW * kH) + 1);
  o.params.effect = "coplanar";
  return o;
}

// Pixels where `frame` is not the detector image the CPU draws from the reference; the
// background may differ by one step (UNORM rounding of the clear colour on other GPUs).
uint64_t mismatches(const ImageRGBA8& frame, const passes::ReferenceFrame& ref, const glm::vec4& bg,
                    std::string& first) {
  const ImageRGBA8 want = passes::coplanarityImage(ref, bg);
  uint64_t bad = 0;
  for (uint32_t p = 0; p < ref.width * ref.height; ++p) {
    const int tol = ref.count(p) == 0 ? 1 : 0;
    bool ok = true;
    for (int k = 0; k < 4; ++k) ok = ok && std::abs(int(frame.pixels[p * 4 + k]) - int(want.pixels[p * 4 + k])) <= tol;
    if (!ok && bad++ == 0)
      first = "pixel " + std::to_string(p) + ": " + std::to_string(ref.count(p)) + " fragments, count " +
              std::to_string(passes::coplanarCount(ref, p)) + ", got rgb " + std::to_string(frame.pixels[p * 4]) +
              "," + std::to_string(frame.pixels[p * 4 + 1]) + "," + std::to_string(frame.pixels[p * 4 + 2]);
  }
  return bad;
}

passes::ReferenceFrame referenceOf(gpu::Context& ctx, const Scene& scene) {
  passes::SceneGpu sg(ctx, scene, kW, kH);
  return passes::captureReference(ctx, sg);
}

}  // namespace

using Coplanarity = GpuTest;

TEST_F(Coplanarity, ExactCopiesAreCoplanarInEveryCoveredPixel) {
  const Scene scene = builtinScene("coplanar?copies=3&mode=exact");
  const passes::ReferenceFrame ref = referenceOf(ctx(), scene);
  uint64_t covered = 0;
  for (uint32_t p = 0; p < kW * kH; ++p) {
    const uint32_t n = ref.count(p);
    if (n == 0) continue;
    ++covered;
    ASSERT_EQ(n % 3, 0u) << "pixel " << p;
    ASSERT_EQ(passes::coplanarCount(ref, p), n) << "pixel " << p << ": every fragment has its two twins";
  }
  ASSERT_GT(covered, 1000u);
  const passes::Coplanarity c = passes::coplanarityOf(ref);
  EXPECT_EQ(c.coveredPixels, covered);
  EXPECT_EQ(c.cp(), 1.0);
  EXPECT_EQ(c.coplanarFragments, ref.total());
  EXPECT_EQ(c.distinctDepths * 3, ref.total());
  EXPECT_DOUBLE_EQ(c.f2bHitRatio(), 1.0 / 3.0);
}

TEST_F(Coplanarity, DetectorCountsEqualTheReferenceCountForEveryABuffer) {
  for (const char* spec : {"coplanar?copies=3&mode=exact", "threecubes", "coplanar?copies=5&mode=exact&mesh=torus"}) {
    // Triangles shuffled and draws reversed: the detector must work from the sorted list.
    const Scene scene = shuffledTriangles(builtinScene(spec), 77);
    std::vector<uint32_t> order(scene.objects.size());
    std::iota(order.rbegin(), order.rend(), 0u);
    passes::SceneGpu sg(ctx(), scene, kW, kH, order);
    const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
    const passes::Coplanarity c = passes::coplanarityOf(ref);
    ASSERT_GT(c.coplanarPixels, 100u) << spec;
    for (const char* m : {"ab_prefix", "ab_fixed", "ab_linked", "sbuffer"}) {
      const tools::MethodResult r = tools::runMethodOn(ctx(), sg, m, detectorOptions(ref.maxPerPixel, ref.total()));
      ASSERT_TRUE(r.supported) << m << ": " << r.skipReason;
      std::string first;
      EXPECT_EQ(mismatches(r.frame, ref, scene.background, first), 0u) << spec << " " << m << ": " << first;
    }
  }
}

TEST_F(Coplanarity, ThreeCubesShowTwoToSixCoplanarFragments) {
  const passes::ReferenceFrame ref = referenceOf(ctx(), builtinScene("threecubes"));
  std::map<uint32_t, uint64_t> hist;
  for (uint32_t p = 0; p < kW * kH; ++p)
    if (ref.count(p)) ++hist[passes::coplanarCount(ref, p)];
  // Front and back faces shared by two or three cubes, top and bottom by two.
  for (uint32_t k : {0u, 2u, 3u, 4u, 6u}) EXPECT_GT(hist[k], 0u) << "no pixel with coplanar count " << k;
  const passes::Coplanarity c = passes::coplanarityOf(ref);
  EXPECT_GT(c.cp(), 0.2);
  EXPECT_LT(c.cp(), 1.0);
  EXPECT_LT(c.f2bHitRatio(), 1.0);
}

TEST_F(Coplanarity, CpIsZeroWithoutCoplanarityAndAsBuiltWithIt) {
  for (const char* spec : {"quads", "synthetic?n=16"}) {  // distinct depths by construction
    const passes::Coplanarity c = passes::coplanarityOf(referenceOf(ctx(), builtinScene(spec)));
    EXPECT_GT(c.coveredPixels, 0u) << spec;
    EXPECT_EQ(c.coplanarPixels, 0u) << spec;
    EXPECT_EQ(c.cp(), 0.0) << spec;
    EXPECT_EQ(c.f2bHitRatio(), 1.0) << spec;
  }
  // The synthetic scene's cp: that share of the covered rectangle holds dup exact copies of
  // all n layers (up to the pixel column the split falls in).
  const float aspect = float(kW) / float(kH);
  for (float cp : {0.25f, 0.5f, 1.0f}) {
    const std::string spec = "synthetic?n=8&pd=0.5&cp=" + std::to_string(cp) + "&dup=3";
    const passes::ReferenceFrame ref = referenceOf(ctx(), builtinScene(spec, aspect));
    const passes::Coplanarity c = passes::coplanarityOf(ref);
    const double columns = std::sqrt(0.5) * kW;  // the rectangle's width in pixels
    EXPECT_NEAR(c.cp(), cp, 1.0 / columns) << spec;
    // Coplanar pixels hold 8 x 3 fragments, all coplanar; the others 8, none.
    EXPECT_EQ(c.coplanarFragments, c.coplanarPixels * 24) << spec;
    EXPECT_EQ(c.maxPerPixel, 24u) << spec;
    EXPECT_EQ(ref.total(), c.coplanarPixels * 24 + (c.coveredPixels - c.coplanarPixels) * 8) << spec;
    EXPECT_EQ(c.distinctDepths, c.coveredPixels * 8) << spec;
  }
}

TEST_F(Coplanarity, ReorderedCopiesLandAFewUlpApart) {
  // Copies of one surface specified differently (corners rotated, split at midpoints): the
  // same depth mathematically, not always in bits. Fragments of a pixel closer than 4096 ULP
  // are one surface; report how far apart its copies are. On lavapipe many neighbouring
  // copies still tie exactly (assets/scenes/README.md has the figures).
  for (const char* spec : {"coplanar?copies=3&mode=reordered", "coplanar?copies=9&mode=reordered",
                           "coplanar?copies=9&mode=reordered&mesh=cube"}) {
    const passes::ReferenceFrame ref = referenceOf(ctx(), builtinScene(spec));
    std::map<uint32_t, uint64_t> spread;  // ULP between a surface's nearest and farthest copy
    uint64_t surfaces = 0, tiedPairs = 0, pairs = 0;
    for (uint32_t p = 0; p < kW * kH; ++p) {
      const auto* f = ref.fragments.data() + ref.begin[p];
      const uint32_t n = ref.count(p);
      for (uint32_t i = 0; i < n;) {
        uint32_t j = i + 1;
        while (j < n && f[j][0] - f[j - 1][0] < 4096) {
          ++pairs;
          tiedPairs += f[j][0] == f[j - 1][0] ? 1 : 0;
          ++j;
        }
        ++spread[f[j - 1][0] - f[i][0]];
        ++surfaces;
        i = j;
      }
    }
    const uint32_t maxSpread = spread.rbegin()->first;
    std::string line;
    for (const auto& [ulp, count] : spread) line += " " + std::to_string(ulp) + ":" + std::to_string(count);
    const passes::Coplanarity c = passes::coplanarityOf(ref);
    std::printf("%s: %llu surfaces, spread in ULP (ulp:surfaces)%s; neighbours tied %llu of %llu; Cp %.4f, Rh(f2b) %.4f\n",
                spec, static_cast<unsigned long long>(surfaces), line.c_str(),
                static_cast<unsigned long long>(tiedPairs), static_cast<unsigned long long>(pairs), c.cp(),
                c.f2bHitRatio());
    RecordProperty(std::string("max_spread_ulp_") + spec, static_cast<int>(maxSpread));
    EXPECT_GT(maxSpread, 0u) << spec << ": the copies should not all be bit-identical";
    // A few ULP for almost every surface; silhouettes (steep depth slopes) stretch a few.
    uint64_t within = 0;
    for (const auto& [ulp, count] : spread) within += ulp <= 32 ? count : 0;
    EXPECT_GE(double(within), 0.99 * double(surfaces)) << spec << ": mathematically coplanar copies, a few ULP apart";
    EXPECT_LT(tiedPairs, pairs) << spec;
  }
}

TEST_F(Coplanarity, F2bHitRatioEqualsTheOnePredictedFromTheReference) {
  // Rh of f2b as Fig. 6.9 reports it next to Cp: f2b keeps one fragment per distinct depth.
  for (const char* spec : {"threecubes", "synthetic?n=8&pd=0.5&cp=0.5"}) {
    const Scene scene = builtinScene(spec, float(kW) / float(kH));
    passes::SceneGpu sg(ctx(), scene, kW, kH);
    const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
    const passes::Coplanarity c = passes::coplanarityOf(ref);
    tools::BenchOptions o = detectorOptions(ref.maxPerPixel, ref.total());
    o.params.effect = "oit";
    const tools::MethodResult r = tools::runMethodOn(ctx(), sg, "f2b", o, &ref);
    EXPECT_EQ(r.accuracy.captured, c.distinctDepths) << spec;
    EXPECT_DOUBLE_EQ(r.accuracy.hitRatio, c.f2bHitRatio()) << spec;
    EXPECT_LT(c.f2bHitRatio(), 1.0) << spec;
  }
}

TEST_F(Coplanarity, RobustPeelingShowsTheReferenceDetectorImageAndF2bShowsNone) {
  // The coplanarity-aware peeling methods keep every coplanar fragment (thesis 6.2: Rh = 1),
  // so the detector drawn from their layers is the reference's; f2b keeps one per depth.
  const Scene scene = builtinScene("threecubes");
  passes::SceneGpu sg(ctx(), scene, kW, kH);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  for (const char* m : {"f2b_2p", "f2b_3p", "dual_2p", "f2b_ll", "dual_ll", "bun_ll"}) {
    const tools::MethodResult r = tools::runMethodOn(ctx(), sg, m, detectorOptions(ref.maxPerPixel, ref.total()));
    if (!r.supported) continue;  // a device without what the method needs
    std::string first;
    EXPECT_EQ(mismatches(r.frame, ref, scene.background, first), 0u) << m << ": " << first;
  }
  const tools::MethodResult f2b = tools::runMethodOn(ctx(), sg, "f2b", detectorOptions(ref.maxPerPixel, ref.total()));
  const auto gray = passes::coplanarPalette(0);
  for (uint32_t p = 0; p < kW * kH; ++p)
    if (ref.count(p)) ASSERT_TRUE(std::equal(gray.begin(), gray.end(), &f2b.frame.pixels[p * 4])) << "pixel " << p;
}
