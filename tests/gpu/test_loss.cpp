// Issue 18, defect 1: no silent loss. A pixel holding 1000 fragments (more than any list a
// resolve sorts, --max-resolve 256, and more than any bounded method keeps) goes through
// every method of the registry, in both arrival orders (lavapipe's arrival order is the
// submission order: LAVAPIPE.md), with storage roomy enough that only the resolve limits
// (slots 1024, pool 64 per pixel; capture overflow is tested in test_abuffer.cpp). Wherever a method's pixels are not
// exactly the reference's, the loss must show in what it reports: geometry or resolve overflow, pixels left at the
// --max-passes bound, or fewer fragments delivered than expected. kb_ab_linked and kb_ab_sbuffer used to report Rh 1,
// every count 0 and wrong pixels.
#include <string>

#include "bench.h"
#include "gpu_test.h"
#include "method.h"
#include "reference/reference.h"
#include "scene/scene.h"
#include "trim/trim_reference.h"
#include "trim/trim_setup.h"

using namespace strata;
using strata::testing::GpuTest;

namespace {
constexpr uint32_t kW = 24, kH = 16;

tools::BenchOptions options() {
  tools::BenchOptions o;
  o.width = kW;
  o.height = kH;
  o.frames = 1;
  o.warmup = 0;
  o.params.slots = 1024;  // every capture holds the 1000 layers: the resolve's 256 is the limit
  o.params.poolPerPixel = 64;
  return o;
}
}  // namespace

using NoSilentLoss = GpuTest;

TEST_F(NoSilentLoss, AThousandLayerPixelInEveryMethodAndBothArrivalOrders) {
  for (const Arrival arrival : {Arrival::FrontToBack, Arrival::BackToFront}) {
    const char* order = arrival == Arrival::FrontToBack ? "front-to-back" : "back-to-front";
    // 1000 parallel quads over the same small rectangle: its pixels hold 1000 fragments.
    const Scene scene = makeSyntheticScene(1000, 0.01f, float(kW) / float(kH), 3, arrival);
    passes::SceneGpu sg(ctx(), scene, kW, kH);
    const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
    ASSERT_EQ(ref.maxPerPixel, 1000u) << order;
    {
      for (const passes::MethodInfo& m : passes::methodRegistry()) {
        if (m.family == "trim") {
          // The trim pass nodes (trim_f2b, trim_dual, trim_2pass) render only the trim: on the
          // 1000-layer pixel every pixel they cannot decide must be flagged, none wrong.
          const passes::TrimSetup setup = passes::trimSetupFor(scene, sg, TrimMode::Trim, std::nullopt, std::nullopt);
          const passes::TrimReference cpu = passes::trimReferenceOf(ref, setup, sg.background());
          tools::BenchOptions o = options();
          o.params.effect = "trim";
          const tools::TrimRun t = tools::runTrimOn(ctx(), sg, m.name, o, setup, &cpu);
          if (!t.supported) continue;
          if (m.name == "trim_2pass") continue;  // classification only: checked in test_trim_peel.cpp
          EXPECT_EQ(t.accuracy.wrongPixels, 0u) << m.name << " (" << order << ")";
          EXPECT_EQ(t.accuracy.exactPixels + t.accuracy.flaggedPixels, t.accuracy.pixels)
              << m.name << " (" << order << ")";
          continue;
        }
        const tools::MethodResult r = tools::runMethodOn(ctx(), sg, m.name, options(), &ref);
        if (!r.supported) continue;  // a missing device feature, named by the method
        const tools::Accuracy& a = r.accuracy;
        const std::string what = m.name + " (" + order + ")";
        const bool exact = a.listsCompared && a.exactPixels == a.pixels && a.captured == a.expected;
        const uint64_t reported = a.geometryOverflow + a.resolveOverflow + r.pixelsLeftAtBound +
                                  (a.expected > a.captured ? a.expected - a.captured : 0);
        if (!exact)
          EXPECT_GT(reported, 0u) << what << ": " << (a.pixels - a.exactPixels)
                                  << " pixels differ from the reference, and no loss is reported (Rh " << a.hitRatio
                                  << ")";
        // The share of the right fragments can only be 1 when nothing was lost.
        EXPECT_LE(a.rightFragments, a.expected) << what;
        if (reported == 0 && a.listsCompared) EXPECT_EQ(a.rightFragments, a.expected) << what;
        if (a.rightFragments < a.expected && a.listsCompared) EXPECT_LT(a.rightRatio, 1.0) << what;
      }
    }
  }
}

// Issue 18, defect 5: the reference image of --effect layer:N and heat:N is that effect
// drawn from the reference (it was the transparency composite, so every right pixel of a
// layer view showed in _diff.png). An exact method matches it; the composite does not.
TEST_F(NoSilentLoss, LayerAndHeatReferenceImagesAreThoseEffects) {
  const Scene scene = builtinScene("default");
  passes::SceneGpu sg(ctx(), scene, 64, 48);
  const passes::ReferenceFrame ref = passes::captureReference(ctx(), sg);
  for (const auto& [effect, layer] : {std::pair<std::string, uint32_t>{"layer", 1}, {"layer", 0}, {"heat", 8}}) {
    tools::BenchOptions o;
    o.width = 64;
    o.height = 48;
    o.frames = 1;
    o.warmup = 0;
    o.params.effect = effect;
    o.params.layer = layer;
    const tools::MethodResult r = tools::runMethodOn(ctx(), sg, "ab_prefix", o, &ref);
    const ImageRGBA8 want = passes::referenceEffectImage(ref, effect, layer, sg.background());
    const ImageCompareResult same = compareImages(r.frame, want, {1, 0.0});
    EXPECT_LE(same.maxChannelDifference, 1) << effect << ":" << layer;
    EXPECT_GT(compareImages(r.frame, ref.transparency, {1, 0.0}).maxChannelDifference, 1)
        << effect << ":" << layer << ": the composite should not pass for this effect";
  }
}
