#include "frame_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "frame/frame.h"

namespace strata::tools {

AutoRun runAuto(gpu::Context& ctx, const Scene& scene, const BenchOptions& opt, const AccuracyRequirement& req,
                uint64_t budget, const passes::ReferenceFrame* reference, bool* calibrated) {
  const passes::CostModel model = passes::loadOrCalibrateCostModel(ctx, calibrated);
  AutoRun r;
  const auto t0 = std::chrono::steady_clock::now();
  // Peeling composites transparency only: another effect needs lists.
  const std::vector<std::string> exclude =
      opt.params.effect == "oit" ? std::vector<std::string>{} : passes::peelingCandidates();
  r.choice = passes::chooseMethodFor(ctx, scene, opt.width, opt.height, req, budget, model, exclude);
  r.chooseMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  BenchOptions o = opt;
  // The choice's parameters; the effect and the run's other settings stay the command line's.
  const passes::MethodParams& c = r.choice.chosen.params;
  o.params.k = c.k;
  o.params.slots = c.slots;
  o.params.poolPerPixel = c.poolPerPixel;
  o.params.counters = c.counters;
  o.params.maxResolve = c.maxResolve;
  o.params.maxPasses = c.maxPasses;
  o.params.peelComposite = c.peelComposite;
  r.result = runMethod(ctx, scene, r.choice.chosen.method, o, reference);
  return r;
}

nlohmann::json toJson(const AutoRun& r) {
  MethodResult named = r.result;
  named.method = r.choice.chosen.method;
  nlohmann::json j = toJson(named);
  j["method"] = "auto";
  const auto& p = r.choice.chosen.params;
  nlohmann::json considered = nlohmann::json::array();
  for (const auto& c : r.choice.considered)
    considered.push_back({{"method", c.method},
                          {"meets", c.predictedMs >= 0},
                          {"why", c.why},
                          {"bytes", c.bytes},
                          {"predicted_ms", c.predictedMs}});
  const auto& s = r.choice.stats;
  j["auto"] = {{"chosen", r.choice.chosen.method},
               {"reason", r.choice.line},
               {"params",
                {{"k", p.k},
                 {"slots", p.slots},
                 {"pool_per_pixel", p.poolPerPixel},
                 {"counters", p.counters},
                 {"max_resolve", p.maxResolve},
                 {"max_passes", p.maxPasses},
                 {"peel_composite", p.peelComposite}}},
               {"predicted_ms", r.choice.chosen.predictedMs},
               {"predicted_bytes", r.choice.chosen.bytes},
               {"choose_ms", r.chooseMs},
               {"stats",
                {{"fragments", s.fragments},
                 {"max_per_pixel", s.maxPerPixel},
                 {"covered_pixels", s.coveredPixels},
                 {"histogram", s.histogram},
                 {"cp", s.cp},
                 {"cp_sample", std::to_string(s.cpSampleWidth) + "x" + std::to_string(s.cpSampleHeight)},
                 {"min_alpha", s.minAlpha}}},
               {"considered", considered}};
  return j;
}

bool meetsRequirement(const Accuracy& a, const AccuracyRequirement& req, const passes::ReferenceFrame& ref) {
  if (!a.computed) return false;
  const bool noLoss = a.geometryOverflow == 0 && a.resolveOverflow == 0;
  switch (req.kind) {
    case AccuracyRequirement::Kind::Exact:
      if (!a.listsCompared) return noLoss && a.hitRatio == 1.0 && a.transparencyError.maxChannelDifference <= 1;
      return noLoss && a.exactPixels == a.pixels && a.expected == a.generated;
    case AccuracyRequirement::Kind::KNearest: {
      uint64_t nearest = 0;  // sum over pixels of min(f(p), K)
      for (uint32_t p = 0; p + 1 < ref.begin.size(); ++p) nearest += std::min(ref.count(p), req.k);
      return noLoss && a.listsCompared && a.exactPixels == a.pixels && a.expected >= nearest;
    }
    case AccuracyRequirement::Kind::Approximate:
      return a.transparencyError.sameSize && a.transparencyError.maxChannelDifference <= int(req.maxImageError);
  }
  return false;
}

std::string autoRegret(const std::vector<MethodResult>& results, const AccuracyRequirement& req,
                       const passes::ReferenceFrame& ref, nlohmann::json& out) {
  const MethodResult* autoRun = nullptr;
  const MethodResult* fastest = nullptr;
  for (const auto& r : results) {
    if (!r.supported) continue;
    if (r.method == "auto") {
      autoRun = &r;
      continue;
    }
    if (meetsRequirement(r.accuracy, req, ref) && (!fastest || r.totalGpuMs.median < fastest->totalGpuMs.median))
      fastest = &r;
  }
  if (!autoRun) return "";
  const bool met = meetsRequirement(autoRun->accuracy, req, ref);
  out = {{"requirement", req.text()}, {"met", met}};
  char b[256];
  if (!fastest) {
    std::snprintf(b, sizeof b, "auto: %s %s; no fixed method of this run meets it", req.text().c_str(),
                  met ? "met" : "MISSED");
    return b;
  }
  const double regret = autoRun->totalGpuMs.median / fastest->totalGpuMs.median;
  out["regret"] = regret;
  out["fastest_meeting"] = fastest->method;
  out["fastest_ms"] = fastest->totalGpuMs.median;
  out["auto_ms"] = autoRun->totalGpuMs.median;
  std::snprintf(b, sizeof b, "auto: %s %s; regret %.2f (auto %.3f ms, fastest meeting it: %s %.3f ms)",
                req.text().c_str(), met ? "met" : "MISSED", regret, autoRun->totalGpuMs.median, fastest->method.c_str(),
                fastest->totalGpuMs.median);
  return b;
}

namespace {
double medianTotal(passes::Frame& f, const BenchOptions& opt) {
  f.run(std::max(opt.warmup, 1u));
  std::vector<double> totals;
  for (uint32_t i = 0; i < std::max(opt.frames, 1u); ++i) {
    double t = 0;
    for (const auto& p : f.run()) t += p.gpuMs;
    totals.push_back(t);
  }
  std::sort(totals.begin(), totals.end());
  return totals[totals.size() / 2];
}
}  // namespace

nlohmann::json runFrameBench(gpu::Context& ctx, const Scene& scene, const BenchOptions& opt, const std::string& method,
                             const std::optional<AccuracyRequirement>& req, const std::optional<uint64_t>& budget,
                             const std::string& pngDir, const std::string& dotDir) {
  passes::FrameOptions fo;
  fo.width = opt.width;
  fo.height = opt.height;
  fo.method = method;
  fo.params = opt.params;
  fo.accuracy = req;
  fo.memoryBudget = budget;
  passes::Frame frame(ctx, scene, fo);
  std::printf("frame: %s", frame.plan().summary().c_str());
  const double ms = medianTotal(frame, opt);
  // The fixed-method frame: every object through the capture the scene-driven frame used
  // for its transparent objects (or the method asked for), as vkbench's method rows do.
  passes::FrameOptions fixedOpt = fo;
  fixedOpt.captureEverything = true;
  if (!frame.plan().transparentMethod.empty()) {
    fixedOpt.method = frame.plan().transparentMethod;
    fixedOpt.params = frame.plan().transparentParams;
  }
  nlohmann::json j{{"plan", frame.plan().summary()},
                   {"passes_built", frame.passesBuilt()},
                   {"passes_live", frame.livePasses()},
                   {"gpu_ms", ms},
                   {"bytes_held", frame.bytesHeld()}};
  if (frame.plan().choice) j["auto"] = frame.plan().choice->line;
  std::printf("frame: %u passes built, %zu live, %.3f ms, %.1f MiB\n", frame.passesBuilt(), frame.livePasses().size(),
              ms, double(frame.bytesHeld()) / 1048576.0);
  const ImageRGBA8 image = frame.image();
  if (!pngDir.empty()) {
    const std::string file = (std::filesystem::path(pngDir) / (scene.name + "_frame.png")).string();
    writePng(file, image);
    j["png"] = file;
  }
  if (!dotDir.empty()) {
    const std::string file = (std::filesystem::path(dotDir) / "frame.dot").string();
    std::ofstream(file) << frame.dot();
    j["dot"] = file;
  }
  if (fixedOpt.method != "auto") {
    // The fixed-method frame may need more storage than the scene-driven one (every
    // fragment): sized for the whole scene when the method is auto's choice.
    if (frame.plan().choice) {
      const auto c = passes::chooseMethodFor(ctx, scene, opt.width, opt.height, req.value_or(scene.frame.accuracy),
                                             budget.value_or(0), passes::loadOrCalibrateCostModel(ctx));
      if (c.chosen.method == fixedOpt.method) fixedOpt.params = c.chosen.params;
      for (const auto& cand : c.considered)
        if (cand.method == fixedOpt.method) fixedOpt.params = cand.params;
    }
    passes::Frame fixed(ctx, scene, fixedOpt);
    const double fixedMs = medianTotal(fixed, opt);
    const ImageRGBA8 fixedImage = fixed.image();
    int diff = 0;
    for (size_t i = 0; i < image.pixels.size() && i < fixedImage.pixels.size(); ++i)
      diff = std::max(diff, std::abs(int(image.pixels[i]) - int(fixedImage.pixels[i])));
    j["fixed"] = {{"method", fixedOpt.method},         {"passes_built", fixed.passesBuilt()},
                  {"passes_live", fixed.livePasses()}, {"gpu_ms", fixedMs},
                  {"bytes_held", fixed.bytesHeld()},   {"max_channel_difference", diff}};
    std::printf(
        "fixed-method frame (%s, every object captured): %u passes built, %zu live, %.3f ms, %.1f MiB; "
        "scene-driven x%.2f of its time; images differ by at most %d levels\n",
        fixedOpt.method.c_str(), fixed.passesBuilt(), fixed.livePasses().size(), fixedMs,
        double(fixed.bytesHeld()) / 1048576.0, ms / fixedMs, diff);
    if (!dotDir.empty()) std::ofstream((std::filesystem::path(dotDir) / "frame_fixed.dot").string()) << fixed.dot();
  }
  return j;
}

}  // namespace strata::tools
