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

/// `--scene-frame`: the scene-driven frame (method "auto" or a fixed capture) and the fixed-method
/// frame (every object through the same capture): passes built and live, GPU ms, bytes, and
/// the largest channel difference between their images. Writes frame.dot / frame_fixed.dot
/// and <scene>_frame.png when the folders are given.
nlohmann::json runFrameBench(gpu::Context& ctx, const Scene& scene, const BenchOptions& opt, const std::string& method,
                             const std::optional<AccuracyRequirement>& req, const std::optional<uint64_t>& budget,
                             const std::string& pngDir, const std::string& dotDir);

}  // namespace strata::tools
