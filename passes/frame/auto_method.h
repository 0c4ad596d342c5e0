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
  /// Cp measured on every pixel (not a sample): what the peeling candidates that lose
  /// coplanar fragments (f2b, dual) need before they can be trusted to be exact.
  bool cpFullResolution() const { return cpSampleWidth == width && cpSampleHeight == height; }
  float minAlpha = 1.0f;   // the smallest object alpha (the approximate bound's)
  uint64_t triangles = 0;  // what every geometry pass draws (vertex and set-up work)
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

/// The cost model: per method, GPU ms = c0 + c1 * x1 + c2 * x2 + c3 * x3 + c4 * x4 + c5 * x5,
/// fitted to timings of a short calibration run on this device. Buffer methods: x1 = Mpixels,
/// x2 = Mfragments, x3 = Msort = sum over pixels of min(f, kept)^2 / 1e6 (the resolve's
/// sorting), x4 = 0 (one or two geometry passes: their triangle work is not modelled), x5 =
/// Mpixels x the slots a pixel keeps (ab_fixed's slots, the k+-buffers' k: storage cleared
/// and walked whatever the scene puts there; 0 for the exactly sized captures). The
/// calibration runs every kept-slot method at two slot counts, so x5 is not confounded with x1. Peeling (f2b,
/// dual, composited pass by pass): every geometry pass draws the whole scene and its step
/// visits every pixel, so x1 = passes x Mpixels, x2 = passes x Mfragments, x3 = 0, x4 = passes
/// x Mtriangles (calibrated on tessellated scenes), with passes = the geometry passes the loop
/// is unrolled to (from the max fragments per pixel of the count pass: F2B L + 1, DUAL
/// 1 + ceil(L / 2), thesis 2.4.2), x5 = 0.
constexpr int kCostTerms = 6;
struct CostModel {
  std::string device;  // the device name the constants were measured on
  std::string version;
  std::map<std::string, std::array<double, kCostTerms>> coefficients;
  double predict(const std::string& method, const MethodParams& p, const SceneStats& s) const;
  bool has(const std::string& method) const { return coefficients.count(method) != 0; }
};

/// The methods auto chooses among: A-buffers and k+-buffers (coplanarity-safe, exact where
/// sized for it) and the peeling methods f2b and dual composited pass by pass (memory
/// independent of the depth complexity; exact where Cp = 0, measured on every pixel).
const std::vector<std::string>& autoCandidates();
/// The peeling candidates: they keep no lists and draw the scene themselves, so a caller that
/// needs lists (effects, k-nearest), or tests against an opaque depth, excludes them.
const std::vector<std::string>& peelingCandidates();
/// The geometry passes a peeling candidate needs to peel every layer of a pixel with
/// `layers` fragments (F2B: L + 1, the last finding nothing; DUAL: 1 + ceil(L / 2)).
uint32_t peelPassesFor(const std::string& method, uint32_t layers);

/// Runs the calibration (a few synthetic scenes per candidate, warmup + 3 frames each).
CostModel calibrateCostModel(gpu::Context& ctx);
/// The cache file for this device: $STRATA_COST_MODEL, else $XDG_CACHE_HOME/strata/ (or
/// ~/.cache/strata/) cost_model_<device>_v<version>.json. A file of another version is stale
/// (calibrated again), not an error.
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
/// When the choice is a peeling method that loses coplanar fragments and Cp was measured on a
/// sample, Cp is measured again on every pixel and the choice made again with it.
AutoChoice chooseMethodFor(gpu::Context& ctx, const Scene& scene, uint32_t width, uint32_t height,
                           const AccuracyRequirement& req, uint64_t budget, const CostModel& model,
                           const std::vector<std::string>& exclude = {});
/// Cp of `scene` on every pixel (an exact capture at full resolution) into `stats`; false
/// (stats unchanged) when that capture does not fit the device.
bool measureFullCoplanarity(gpu::Context& ctx, const Scene& scene, SceneStats& stats);

}  // namespace strata::passes
