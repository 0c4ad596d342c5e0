// vkbench's engine: runs methods on a scene through the render graph and collects per-pass
// GPU times, CPU wall time, memory held and the frame; separate from main() for testing.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gpu/context.h"
#include "image/image.h"
#include "method.h"
#include "reference/reference.h"
#include "scene/scene.h"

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
  uint64_t generated = 0;    // fragments rasterized (occlusion query of the reference)
  uint64_t captured = 0;     // fragments the method delivered to its resolve
  uint64_t expected = 0;     // what an exact method of this kind delivers (k nearest for k-buffers)
  double hitRatio = 0.0;     // Rh = captured / generated (k-buffers: / expected)
  uint64_t exactPixels = 0;  // pixels whose sorted list equals the reference's (and, when the
                             // frame is transparency, whose colour matches within 1)
  uint64_t rightFragments = 0;  // expected fragments delivered in exact pixels (a lower bound on
                                // the right fragments delivered: a digest cannot tell which
                                // fragments of a wrong list are right)
  double rightRatio = 0.0;      // Rr = rightFragments / expected: 1 only when every pixel is right
  bool listsCompared = true; // false: the method keeps no lists (peeling, --peel-composite)
  uint64_t pixels = 0;
  uint64_t geometryOverflow = 0;         // fragments the capture could not store
  uint64_t resolveOverflow = 0;          // stored fragments the resolve could not sort
  ImageCompareResult transparencyError;  // against the reference composite
  uint64_t bytesNeeded = 0;              // exact storage of the generated fragments in the method's layout
};

struct MethodResult {
  std::string method;
  bool supported = true;
  std::string skipReason;
  std::vector<PassResult> passes;
  Stats totalGpuMs;
  Stats cpuWallMs;
  uint64_t bytesHeld = 0;   // transient graph resources + the method's own
  uint64_t sceneBytes = 0;  // the scene's buffers (shared by all methods)
  std::string dot;          // the compiled graph
  ImageRGBA8 frame;
  Accuracy accuracy;
  uint32_t geometryPassesRun = 0;  // peeling: passes the last frame ran (0: fixed by the method)
  uint32_t layersPeeled = 0;       // peeling: iterations that peeled something (F2B: layers)
  uint32_t pixelsLeftAtBound = 0;  // peeling: pixels with layers left when --max-passes stopped it
  uint32_t culledObjectIterations = 0;  // peeling with --culling: object draws skipped, per iteration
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

/// The reference of `scene` at the options' size.
passes::ReferenceFrame referenceFor(gpu::Context& ctx, const Scene& scene, const BenchOptions& opt);

/// Passes that serve the benchmark, not the method (excluded from the method's total).
bool isAnalysisPass(const std::string& pass);

nlohmann::json toJson(const MethodResult& r);

}  // namespace strata::tools
