// vkbench's hooks for issue 13, library code beside bench.*: `--methods auto` (measure the
// scene, choose, run the choice; its regret against the fixed methods of the same run) and
// `--scene-frame` (the scene-driven frame of passes/frame against a fixed-method frame).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench.h"
#include "frame/auto_method.h"

namespace strata::tools {

struct AutoRun {
  MethodResult result;  // result.method is "auto"
  passes::AutoChoice choice;
  double chooseMs = 0;  // CPU wall time of the statistics and the choice (once per scene)
};
/// Chooses with the device's cost model (loaded or calibrated: `calibrated` says) and runs
/// the choice like any method (against `reference` when given).
AutoRun runAuto(gpu::Context& ctx, const Scene& scene, const BenchOptions& opt, const AccuracyRequirement& req,
                uint64_t budget, const passes::ReferenceFrame* reference, bool* calibrated = nullptr);
nlohmann::json toJson(const AutoRun& r);

/// Whether a run's accuracy meets `req`: exact (every fragment of every pixel, right, none
/// lost), k-nearest K (every pixel's list right and at least its K nearest delivered), or
/// approximate E (the transparency image within E levels of the reference composite).
bool meetsRequirement(const Accuracy& a, const AccuracyRequirement& req, const passes::ReferenceFrame& ref);

/// The regret of auto in this run: its time over the fastest fixed method that meets the
/// requirement. One line, and the same in `out` (JSON).
std::string autoRegret(const std::vector<MethodResult>& results, const AccuracyRequirement& req,
                       const passes::ReferenceFrame& ref, nlohmann::json& out);

/// One configuration of an interleaved timing: a registry method with its parameters.
struct TimedConfig {
  std::string label;  // "auto" or the method's name
  std::string method;
  passes::MethodParams params;
};
/// Builds every configuration's graph on one upload of the scene (the same draw order for
/// all) and times them interleaved: `warmup` rounds, then `rounds` rounds in which every graph
/// runs once, the order rotated by one each round, so load that comes and goes on a shared
/// machine falls on every configuration alike instead of on whichever ran during it. Returns
/// each configuration's total GPU ms per measured round.
std::vector<std::vector<double>> timeInterleaved(gpu::Context& ctx, const passes::SceneGpu& scene,
                                                 const std::vector<TimedConfig>& configs, uint32_t warmup,
                                                 uint32_t rounds);

/// Regret with its uncertainty: median(auto) / min over `fixed` of median, and a 95 %
/// percentile bootstrap interval: the rounds resampled with replacement (the same rounds for
/// every series, which ran interleaved: paired), the fastest chosen again in each resample, so
/// a near tie between fixed methods widens the interval.
struct RegretEstimate {
  double regret = 0, lo = 0, hi = 0;
  size_t fastest = 0;      // index into `fixed` of the fastest by median
  double pWithinGoal = 0;  // share of the resamples with regret <= goal
  std::string verdict;     // "meets" (hi <= goal), "misses" (lo > goal), "within noise" (the rest)
};
RegretEstimate regretOf(const std::vector<double>& autoMs, const std::vector<std::vector<double>>& fixedMs,
                        double goal = 1.15, uint32_t resamples = 2000, uint64_t seed = 1);

/// `vkbench --regret N`: auto's choice and every candidate with the parameters that make it
/// meet the requirement (the ones the policy considered meeting), each run once against the
/// exact reference (does it meet it?), then all of them and auto's choice (its own instance)
/// timed interleaved (`opt.warmup` rounds, N rounds); prints a row per configuration
/// (predicted and measured ms) and the regret line with its interval and verdict; returns the
/// same as JSON. `met` is whether auto met the requirement.
nlohmann::json runRegret(gpu::Context& ctx, const Scene& scene, const BenchOptions& opt, const AccuracyRequirement& req,
                         uint64_t budget, uint32_t rounds, bool& met);

/// `--scene-frame`: the scene-driven frame (method "auto" or a fixed capture) and the fixed-method
/// frame (every object through the same capture): passes built and live, GPU ms, bytes, and
/// the largest channel difference between their images. Writes frame.dot / frame_fixed.dot
/// and <scene>_frame.png when the folders are given.
nlohmann::json runFrameBench(gpu::Context& ctx, const Scene& scene, const BenchOptions& opt, const std::string& method,
                             const std::optional<AccuracyRequirement>& req, const std::optional<uint64_t>& budget,
                             const std::string& pngDir, const std::string& dotDir);

}  // namespace strata::tools
