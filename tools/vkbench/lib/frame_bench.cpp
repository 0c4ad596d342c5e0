#include "frame_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>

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

std::vector<std::vector<double>> timeInterleaved(gpu::Context& ctx, const passes::SceneGpu& scene,
                                                 const std::vector<TimedConfig>& configs, uint32_t warmup,
                                                 uint32_t rounds) {
  struct Built {
    std::unique_ptr<passes::Method> method;
    std::unique_ptr<graph::Graph> graph;
    std::unique_ptr<gpu::GraphExecutor> ex;
  };
  std::vector<Built> built;
  for (const TimedConfig& c : configs) {
    Built b;
    b.method = passes::findMethod(c.method).create(ctx, c.params);
    b.method->prepare(scene);
    b.graph = std::make_unique<graph::Graph>();
    const auto h = scene.importInto(*b.graph);
    b.graph->markOutput(b.method->build(*b.graph, scene, h));
    b.ex = std::make_unique<gpu::GraphExecutor>(ctx, *b.graph);
    scene.bind(*b.ex, h);
    b.ex->record();
    built.push_back(std::move(b));
  }
  std::vector<std::vector<double>> ms(configs.size());
  const size_t n = configs.size();
  for (uint32_t r = 0; r < warmup + rounds; ++r)
    for (size_t i = 0; i < n; ++i) {
      const size_t c = (i + r) % n;  // rotated: each configuration takes every position in turn
      double total = 0;
      for (const auto& t : built[c].ex->run()) total += t.gpuMs;
      if (r >= warmup) ms[c].push_back(total);
    }
  return ms;
}

namespace {
double medianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
}  // namespace

RegretEstimate regretOf(const std::vector<double>& autoMs, const std::vector<std::vector<double>>& fixedMs, double goal,
                        uint32_t resamples, uint64_t seed) {
  RegretEstimate e;
  if (autoMs.empty() || fixedMs.empty()) return e;
  const auto ratio = [&](const std::vector<double>& a, const std::vector<std::vector<double>>& f, size_t* fastest) {
    double best = 0;
    for (size_t i = 0; i < f.size(); ++i) {
      const double m = medianOf(f[i]);
      if (i == 0 || m < best) {
        best = m;
        if (fastest) *fastest = i;
      }
    }
    return medianOf(a) / best;
  };
  e.regret = ratio(autoMs, fixedMs, &e.fastest);
  // Resampled by round: one draw of round indices for every series, since the rounds ran
  // interleaved, a round's load falls on all of them alike (a paired bootstrap; series of
  // unequal length are resampled each on its own).
  std::mt19937_64 rng(seed);
  bool paired = true;
  for (const auto& v : fixedMs) paired = paired && v.size() == autoMs.size();
  const auto resample = [&](const std::vector<double>& v, const std::vector<size_t>& idx) {
    std::vector<double> out(v.size());
    if (paired) {
      for (size_t i = 0; i < v.size(); ++i) out[i] = v[idx[i]];
    } else {
      std::uniform_int_distribution<size_t> pick(0, v.size() - 1);
      for (double& x : out) x = v[pick(rng)];
    }
    return out;
  };
  std::vector<double> rs;
  uint32_t within = 0;
  std::uniform_int_distribution<size_t> round(0, autoMs.size() - 1);
  for (uint32_t b = 0; b < resamples; ++b) {
    std::vector<size_t> idx(autoMs.size());
    for (size_t& i : idx) i = round(rng);
    std::vector<std::vector<double>> f;
    for (const auto& v : fixedMs) f.push_back(resample(v, idx));
    const double r = ratio(resample(autoMs, idx), f, nullptr);
    rs.push_back(r);
    within += r <= goal ? 1 : 0;
  }
  std::sort(rs.begin(), rs.end());
  e.lo = rs[size_t(0.025 * (rs.size() - 1))];
  e.hi = rs[size_t(0.975 * (rs.size() - 1))];
  e.pWithinGoal = double(within) / resamples;
  e.verdict = e.hi <= goal ? "meets" : e.lo > goal ? "misses" : "within noise";
  return e;
}

nlohmann::json runRegret(gpu::Context& ctx, const Scene& scene, const BenchOptions& opt, const AccuracyRequirement& req,
                         uint64_t budget, uint32_t rounds, bool& met) {
  bool calibrated = false;
  const passes::CostModel model = passes::loadOrCalibrateCostModel(ctx, &calibrated);
  if (calibrated)
    std::printf("cost model calibrated on %s -> %s\n", ctx.deviceName().c_str(), passes::costModelPath(ctx).c_str());
  const std::vector<std::string> exclude =
      opt.params.effect == "oit" ? std::vector<std::string>{} : passes::peelingCandidates();
  const passes::AutoChoice choice =
      passes::chooseMethodFor(ctx, scene, opt.width, opt.height, req, budget, model, exclude);
  std::printf("%s\n", choice.line.c_str());
  // The configurations: auto's choice, then every candidate the policy found meeting (with
  // the parameters that make it meet), each checked against the exact reference first.
  const passes::ReferenceFrame ref = referenceFor(ctx, scene, opt);
  std::vector<TimedConfig> configs{{"auto", choice.chosen.method, choice.chosen.params}};
  std::vector<const passes::Candidate*> fixed;
  std::vector<bool> meets{true};
  for (const auto& c : choice.considered) {
    if (c.predictedMs < 0) continue;  // misses by the policy's own reckoning (or the budget)
    configs.push_back({c.method, c.method, c.params});
    fixed.push_back(&c);
  }
  BenchOptions once = opt;
  once.frames = 1;
  once.warmup = 0;
  nlohmann::json rows = nlohmann::json::array();
  for (size_t i = 0; i < configs.size(); ++i) {
    once.params = configs[i].params;
    const MethodResult r = runMethod(ctx, scene, configs[i].method, once, &ref);
    const bool ok = r.supported && meetsRequirement(r.accuracy, req, ref);
    if (i == 0)
      met = ok;
    else
      meets.push_back(ok);
  }
  passes::SceneGpu sg(ctx, scene, opt.width, opt.height);
  auto ms = timeInterleaved(ctx, sg, configs, std::max(opt.warmup, 1u), rounds);
  // Auto's choice is also one of the fixed rows (the same method and parameters): both
  // instances time the same configuration, so their per-round mean stands for it in both
  // roles, and a regret above 1 can then only come from another candidate being faster.
  const auto same = [](const TimedConfig& a, const TimedConfig& b) {
    const auto& p = a.params;
    const auto& q = b.params;
    return a.method == b.method && p.k == q.k && p.slots == q.slots && p.poolPerPixel == q.poolPerPixel &&
           p.counters == q.counters && p.maxResolve == q.maxResolve && p.maxPasses == q.maxPasses &&
           p.peelComposite == q.peelComposite;
  };
  std::vector<double> autoMs = ms[0];
  std::string pooled;
  for (size_t i = 1; i < configs.size(); ++i)
    if (meets[i] && same(configs[0], configs[i]) && ms[i].size() == ms[0].size()) {
      for (size_t r = 0; r < autoMs.size(); ++r) autoMs[r] = 0.5 * (ms[0][r] + ms[i][r]);
      ms[i] = autoMs;
      pooled = configs[i].label;
    }
  std::vector<std::vector<double>> fixedMs;
  std::vector<size_t> fixedIndex;
  for (size_t i = 1; i < configs.size(); ++i)
    if (meets[i]) {
      fixedMs.push_back(ms[i]);
      fixedIndex.push_back(i);
    }
  std::printf("%-12s %12s %12s %22s  %s\n", "config", "predicted", "median ms", "(min..max)", "meets");
  for (size_t i = 0; i < configs.size(); ++i) {
    const Stats st = statsOf(ms[i]);
    const double predicted = i == 0 ? choice.chosen.predictedMs : fixed[i - 1]->predictedMs;
    std::printf("%-12s %12.3f %12.3f %10.3f..%-10.3f  %s\n", configs[i].label.c_str(), predicted, st.median, st.min,
                st.max, (i == 0 ? met : bool(meets[i])) ? "yes" : "NO");
    rows.push_back({{"config", configs[i].label},
                    {"method", configs[i].method},
                    {"predicted_ms", predicted},
                    {"ms", ms[i]},
                    {"median_ms", st.median},
                    {"meets", i == 0 ? met : bool(meets[i])}});
  }
  nlohmann::json j{{"requirement", req.text()},
                   {"met", met},
                   {"chosen", choice.chosen.method},
                   {"reason", choice.line},
                   {"rounds", rounds},
                   {"warmup", std::max(opt.warmup, 1u)},
                   {"configs", rows}};
  if (fixedMs.empty()) {
    std::printf("regret: auto %s %s; no other candidate meets it\n", req.text().c_str(), met ? "met" : "MISSED");
    return j;
  }
  if (!pooled.empty())
    std::printf("auto's choice is the %s row's configuration: the two instances' per-round mean times it\n",
                pooled.c_str());
  j["pooled_with"] = pooled;
  const RegretEstimate e = regretOf(autoMs, fixedMs);
  const std::string& fastest = configs[fixedIndex[e.fastest]].label;
  // Whether the model ranked the candidates as measured: auto's choice against the fastest.
  std::printf(
      "regret: auto %s %s; regret %.2f [95%% %.2f..%.2f] over %u interleaved rounds (auto %s %.3f ms, fastest "
      "meeting it: %s %.3f ms); goal 1.15: %s (p %.2f)\n",
      req.text().c_str(), met ? "met" : "MISSED", e.regret, e.lo, e.hi, rounds, choice.chosen.method.c_str(),
      medianOf(autoMs), fastest.c_str(), medianOf(fixedMs[e.fastest]), e.verdict.c_str(), e.pWithinGoal);
  j["regret"] = {{"value", e.regret},          {"ci95", {e.lo, e.hi}},
                 {"verdict", e.verdict},       {"p_within_goal", e.pWithinGoal},
                 {"fastest", fastest},         {"fastest_ms", medianOf(fixedMs[e.fastest])},
                 {"auto_ms", medianOf(autoMs)}};
  return j;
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
