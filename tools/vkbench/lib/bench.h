// vkbench's engine (library strata_bench): runs methods on a scene through the render graph
// and collects per-pass GPU times, CPU wall time, memory held, the frame and the accuracy
// against the exact reference. The tests link it as vkbench does.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gpu/context.h"
#include "image/image.h"
#include "method.h"
#include "peel/trim_peel.h"
#include "reference/reference.h"
#include "scene/scene.h"
#include "trim/trim_reference.h"

namespace strata::tools {

struct Stats {
  double median = 0, min = 0, max = 0;
};
Stats statsOf(std::vector<double> v);

struct PassResult {
  std::string name;
  Stats gpuMs;
};

/// Accuracy against the exact reference (METHODS.md "Accuracy").
struct Accuracy {
  bool computed = false;
  uint64_t generated = 0;       // fragments rasterized (occlusion query of the reference)
  uint64_t captured = 0;        // fragments the method delivered to its resolve
  uint64_t expected = 0;        // what an exact method of this kind delivers (k nearest for k-buffers)
  double hitRatio = 0.0;        // Rh = captured / generated (k-buffers: / expected)
  uint64_t exactPixels = 0;     // pixels whose sorted list equals the reference's (and, when the
                                // frame is transparency, whose colour matches within 1)
  uint64_t rightFragments = 0;  // expected fragments delivered in exact pixels (a lower bound on
                                // the right fragments delivered: a digest cannot tell which
                                // fragments of a wrong list are right)
  double rightRatio = 0.0;      // Rr = rightFragments / expected: 1 only when every pixel is right
  bool listsCompared = true;    // false: the method keeps no lists (peeling, --peel-composite)
  uint64_t pixels = 0;
  uint64_t geometryOverflow = 0;         // fragments the capture could not store
  uint64_t resolveOverflow = 0;          // stored fragments the resolve could not sort
  ImageCompareResult transparencyError;  // against the reference composite (k-buffers: of the k nearest)
  // Against the full reference, for every method alike (the accuracy-time chart's axis): a
  // k-buffer's pixel is right only when it holds every fragment of the pixel, and its image
  // is compared with the composite of all of them (issue 15).
  uint64_t fullExactPixels = 0;
  ImageCompareResult fullTransparencyError;
  uint64_t bytesNeeded = 0;  // exact storage of the generated fragments in the method's layout
};

/// Trim variants run as methods (passes/peel/trim_peel.h): the picked primitive per pixel
/// against the CPU reference of what the variant computes.
struct TrimPeelAccuracy {
  bool computed = false;
  uint64_t pixels = 0;
  uint64_t exactPixels = 0;       // pick and flags equal the reference's
  uint64_t openPixels = 0;        // flagged open (the whole count is not 0)
  uint64_t unresolvedPixels = 0;  // flagged unresolved (the bound on passes stopped them)
  uint64_t differsFromTrim = 0;   // classification only: pixels whose answer is not the trim's
};

/// The passes of an unrolled loop (`<method>.it<i>.<kind>`: peeling's iterations) folded
/// into one row per kind: the sums of their medians / minima / maxima over every copy and
/// over the copies that ran (the first `iterationsRun`), and the mean per copy that ran;
/// every other pass is one row of its own (copies 1).
struct PassGroup {
  std::string name;     // "<method>.it*.<kind>" for a folded kind
  Stats sumMs;          // over every copy (the skipped ones cost their attachment clears)
  double ranSumMs = 0;  // median sum over the copies that ran
  uint32_t copies = 1, ran = 1;
};
std::vector<PassGroup> foldIterationPasses(const std::vector<PassResult>& passes, uint32_t iterationsRun);

struct MethodResult {
  std::string method;
  bool supported = true;
  std::string skipReason;
  std::vector<PassResult> passes;
  Stats totalGpuMs;
  Stats cpuWallMs;
  uint64_t bytesHeld = 0;  // transient graph resources + the method's own
  // Of bytesHeld, the pool in which vkbench keeps the peeled layers (heads, links, nodes) so
  // that the effects and the accuracy check can read them: the benchmark's, not the method's
  // (a peeling method itself needs only bytesNeeded). 0 for every other method.
  uint64_t keptLayerBytes = 0;
  // Of bytesHeld, the frame's output image (RGBA8, width x height x 4), which every method
  // makes, the Z-buffer too: not part of a method's storage, nor of its exact need.
  uint64_t outputBytes = 0;
  // The method's own storage, compared with the exact need (Accuracy::bytesNeeded).
  uint64_t storageBytes() const { return bytesHeld - keptLayerBytes - outputBytes; }
  uint64_t sceneBytes = 0;  // the scene's buffers (shared by all methods)
  std::string dot;          // the compiled graph
  ImageRGBA8 frame;
  Accuracy accuracy;
  uint32_t geometryPassesRun = 0;       // peeling: passes the last frame ran (0: fixed by the method)
  uint32_t layersPeeled = 0;            // peeling: iterations that peeled something (F2B: layers)
  uint32_t pixelsLeftAtBound = 0;       // peeling: pixels with layers left when --max-passes stopped it
  uint32_t culledObjectIterations = 0;  // peeling with --culling: object draws skipped, per iteration
  uint32_t iterationsRun = 0;           // peeling: loop iterations the last frame ran (of the unrolled ones)
  std::vector<uint32_t> trimPicks;      // trim variants: the pick buffer, uvec2 per pixel
  TrimPeelAccuracy trim;                // trim variants: against the CPU reference
};

struct BenchOptions {
  uint32_t width = 1024, height = 768;
  uint32_t frames = 5, warmup = 1;
  passes::MethodParams params;
};

/// Runs one method; with `reference` (of the same scene, size and draw order) also measures
/// its accuracy.
MethodResult runMethod(gpu::Context& ctx, const Scene& scene, const std::string& method, const BenchOptions& opt,
                       const passes::ReferenceFrame* reference = nullptr);

/// As runMethod, on a scene already uploaded (with its draw order).
MethodResult runMethodOn(gpu::Context& ctx, const passes::SceneGpu& scene, const std::string& method,
                         const BenchOptions& opt, const passes::ReferenceFrame* reference = nullptr);

/// What a trim variant computes with these parameters (rule, clip / cap, mode).
passes::TrimPeelSetup trimSetupFor(const passes::SceneGpu& scene, const passes::MethodParams& p,
                                   const std::string& method);
/// What a trim variant must write per pixel: the trim reference's answer (passes/trim) when it
/// trims, passes/peel/trim_peel.h's when it classifies only; with the passes model.
std::vector<passes::TrimPeelPixel> trimExpected(const passes::ReferenceFrame& ref, const passes::SceneGpu& scene,
                                                const passes::MethodParams& p, const std::string& method);
/// A trim variant's pick buffer against trimExpected.
TrimPeelAccuracy trimAccuracy(const passes::ReferenceFrame& ref, const passes::SceneGpu& scene,
                              const passes::MethodParams& p, const std::string& method,
                              const std::vector<uint32_t>& picks);

/// The reference of `scene` at the options' size.
passes::ReferenceFrame referenceFor(gpu::Context& ctx, const Scene& scene, const BenchOptions& opt);

/// Trim / CSG / collide (thesis ch. 8) on one method: any method whose Method::buildTrim
/// yields a pick buffer (the captures' resolve, peeling or two-pass trim nodes).
struct TrimAccuracy {
  uint64_t pixels = 0;
  uint64_t exactPixels = 0;    // pick (and, where the list was whole, flags and pairs) as the CPU reference's
  uint64_t flaggedPixels = 0;  // kTrimFlagOverflow / kTrimFlagUnresolved: the method said it could not tell
  uint64_t wrongPixels = 0;    // unflagged pixels that differ from the reference: must be 0
  uint64_t openPixels = 0;     // kTrimFlagOpen as the method reported it
  uint64_t collidingPixels = 0;
  uint64_t geometryOverflow = 0;  // the capture's own count (lost fragments)
};
struct TrimRun {
  bool supported = false;  // the method has a trim variant (Method::buildTrim)
  std::vector<PassResult> passes;
  Stats totalGpuMs;
  uint64_t bytesHeld = 0;
  ImageRGBA8 frame;
  std::vector<std::array<uint32_t, 2>> picks;  // per pixel: pick, flags
  std::vector<std::array<uint32_t, 2>> pairs;  // collide: pair bits, low and high words
  TrimAccuracy accuracy;                       // against `reference` when given
  uint32_t geometryPassesRun = 0;
  uint32_t iterations = 0;         // peeling trim variants: iterations run
  uint32_t pixelsLeftAtBound = 0;  // peeling trim variants: pixels still walking at --max-passes
};
/// Runs `method` with the trim effect `setup` on the uploaded scene (the same upload the
/// CPU reference `reference` was computed from, when given) for opt.warmup + opt.frames.
TrimRun runTrimOn(gpu::Context& ctx, const passes::SceneGpu& scene, const std::string& method, const BenchOptions& opt,
                  const passes::TrimSetup& setup, const passes::TrimReference* reference = nullptr);
/// Pixel by pixel against the CPU reference: exact = same pick; on pixels the method did
/// not flag, also the same Open and Collide flags and pair bits.
TrimAccuracy compareTrim(const TrimRun& run, const passes::TrimReference& reference);

/// A classification-only run (trim_2pass, --trim-classify) against what it computes
/// (passes/peel/trim_peel.h: the cap or the nearest layer behind the plane), not the trim.
TrimAccuracy classifyAccuracy(const TrimRun& run, const passes::ReferenceFrame& ref, const passes::TrimSetup& setup);

/// Passes that serve the benchmark, not the method (excluded from the method's total).
bool isAnalysisPass(const std::string& pass);

nlohmann::json toJson(const MethodResult& r);

}  // namespace strata::tools
