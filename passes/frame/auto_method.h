// Automatic method choice (issue 13): cheap scene statistics measured on the GPU, the
// candidates' memory by the registry's formulas, a cost model whose constants were measured
// on this device, and a policy that picks the capture (and its k, slots, pool, counters) that
// meets the frame's accuracy requirement within its memory budget at the least predicted cost.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/scene_gpu.h"
#include "gpu/context.h"
#include "method.h"
#include "scene/scene.h"

namespace strata::passes {

/// What the policy reads, measured on the GPU: a count pass (fragments per pixel: total,
/// max, histogram), the same count against a depth image when one is given (the fragments
/// the frame builder captures), and the coplanarity Cp of a reduced-resolution exact capture.
struct SceneStats {
  uint32_t width = 0, height = 0;
  uint64_t fragments = 0;    // F: what a capture stores (depth-tested when a depth was given)
  uint64_t untested = 0;     // every fragment of the scene: what exact methods' sizing counts
  uint32_t maxPerPixel = 0;  // of the captured fragments
  uint64_t coveredPixels = 0;
  std::vector<uint64_t> histogram;  // histogram[c]: pixels with c captured fragments, c <= maxPerPixel
  double cp = 0.0;                  // coplanarity (thesis 6.5) at the sampled resolution
  uint32_t cpSampleWidth = 0, cpSampleHeight = 0;
  float minAlpha = 1.0f;  // the smallest object alpha (the approximate bound's)
  /// Sum over pixels of min(f(p), k), and of min(f(p), k)^2 (the resolve's sort work).
  uint64_t sumMin(uint32_t k) const;
  double sumMinSquared(uint32_t k) const;
  uint64_t pixels() const { return uint64_t(width) * height; }
};

/// Measures `scene` at width x height: one graph with a count pass of every fragment and,
/// with `opaque`, the Z-buffer of `opaque` and a second count of `scene` tested against its
/// depth (the fragments the frame builder captures); then Cp from an exact capture at
/// 1 / cpSampleDivisor of the resolution each way (0: no Cp).
SceneStats measureSceneStats(gpu::Context& ctx, const Scene& scene, uint32_t width, uint32_t height,
                             const Scene* opaque = nullptr, uint32_t cpSampleDivisor = 4);

/// One candidate: a registry method with the parameters that make it meet a requirement.
struct Candidate {
  std::string method;
  MethodParams params;
  uint64_t bytes = 0;      // storage it allocates (the registry's memory formula, in numbers)
  double predictedMs = 0;  // by the cost model
  std::string why;         // why it meets (or misses) the requirement
};

/// Storage a method allocates for these statistics and parameters: the registry's formula
/// (passes/method.cpp "memory") as numbers, plus the resolve's RGBA8 image.
uint64_t methodBytes(const std::string& method, const MethodParams& p, const SceneStats& s);

/// The cost model: per method, GPU ms = c0 + c1 * Mpixels + c2 * Mfragments + c3 * Msort,
/// where Msort = sum over pixels of min(f, kept)^2 / 1e6 (the resolve's sorting). The
/// constants are fitted to timings of a short calibration run on this device.
struct CostModel {
  std::string device;  // the device name the constants were measured on
  std::string version;
  std::map<std::string, std::array<double, 4>> coefficients;
  double predict(const std::string& method, const MethodParams& p, const SceneStats& s) const;
  bool has(const std::string& method) const { return coefficients.count(method) != 0; }
};

/// The methods auto chooses among (A-buffers and k+-buffers: coplanarity-safe, exact where
/// sized for it).
const std::vector<std::string>& autoCandidates();

/// Runs the calibration (a few synthetic scenes per candidate, warmup + 3 frames each).
CostModel calibrateCostModel(gpu::Context& ctx);
/// The cache file for this device: $STRATA_COST_MODEL, else $XDG_CACHE_HOME/strata/ (or
/// ~/.cache/strata/) cost_model_<device>.json.
std::string costModelPath(const gpu::Context& ctx);
/// Loads the cached model of this device, or calibrates and stores it. Throws InputError
/// naming the file when it exists but is malformed.
CostModel loadOrCalibrateCostModel(gpu::Context& ctx, bool* calibrated = nullptr);
CostModel parseCostModel(const std::string& json, const std::string& source);
std::string costModelJson(const CostModel& m);

/// The choice and the reason, in one line ("auto -> sbuffer: exact required, ...").
struct AutoChoice {
  Candidate chosen;
  std::vector<Candidate> considered;  // every candidate, meeting or not (why says)
  std::string line;
  SceneStats stats;
};
/// Picks the cheapest candidate meeting `req` within `budget` bytes (0: no budget) on this
/// device. Throws InputError(source, ...) when none does, naming the smallest need.
/// `exclude`: candidates not to take (the frame builder's methods already in its graph:
/// one graph holds one instance of a method, whose pass names are its own).
AutoChoice chooseMethod(const SceneStats& stats, const AccuracyRequirement& req, uint64_t budget,
                        const CostModel& model, const gpu::DeviceFeatures& features, uint64_t bindingLimit,
                        const std::string& source, const std::vector<std::string>& exclude = {});
/// Measures the whole scene (every object captured, as vkbench's methods do) and chooses.
AutoChoice chooseMethodFor(gpu::Context& ctx, const Scene& scene, uint32_t width, uint32_t height,
                           const AccuracyRequirement& req, uint64_t budget, const CostModel& model);

}  // namespace strata::passes
