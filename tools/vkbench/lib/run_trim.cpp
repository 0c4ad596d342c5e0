// Trim / CSG / collide (thesis ch. 8) runs: every method with a trim variant against the CPU
// trim reference, one configuration per run.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "core/error.h"
#include "image/image.h"
#include "run.h"
#include "tables.h"
#include "trim/trim_setup.h"

namespace strata::bench {

namespace {

// One row of the trim table: time, bytes, passes, exact / flagged / wrong / open / collide.
void printTrimRow(const std::string& m, const tools::TrimRun& r, bool hasReference) {
  const bool cpu = hasReference;
  const tools::TrimAccuracy& acc = r.accuracy;
  char range[64], exact[32], passes[16];
  std::snprintf(range, sizeof range, "(%.3f..%.3f)", r.totalGpuMs.min, r.totalGpuMs.max);
  std::snprintf(exact, sizeof exact, "%.2f%%", cpu ? 100.0 * double(acc.exactPixels) / double(acc.pixels) : 0.0);
  std::snprintf(passes, sizeof passes, "%u", r.geometryPassesRun);
  std::printf("%-14s %10.3f %22s %12s %8s %9s %9llu %8s %8llu %9llu %8llu\n", m.c_str(), r.totalGpuMs.median, range,
              humanBytes(r.bytesHeld).c_str(), r.geometryPassesRun ? passes : "-", cpu ? exact : "-",
              static_cast<unsigned long long>(acc.flaggedPixels), cpu ? std::to_string(acc.wrongPixels).c_str() : "-",
              static_cast<unsigned long long>(acc.openPixels), static_cast<unsigned long long>(acc.collidingPixels),
              static_cast<unsigned long long>(acc.geometryOverflow));
}

// The method's JSON entry: times, passes, bytes, the trim accuracy (null where not measured).
void addTrimJson(nlohmann::json& j, const tools::TrimRun& r, bool hasReference) {
  const bool cpu = hasReference;
  const tools::TrimAccuracy& acc = r.accuracy;
  j["supported"] = true;
  j["total_gpu_ms"] = {{"median", r.totalGpuMs.median}, {"min", r.totalGpuMs.min}, {"max", r.totalGpuMs.max}};
  nlohmann::json ps = nlohmann::json::array();
  for (const auto& p : r.passes) ps.push_back({{"pass", p.name}, {"gpu_ms", p.gpuMs.median}});
  j["passes"] = ps;
  j["bytes_held"] = r.bytesHeld;
  if (r.geometryPassesRun) j["geometry_passes_run"] = r.geometryPassesRun;
  if (r.iterations) j["iterations_run"] = r.iterations;
  if (r.pixelsLeftAtBound) j["pixels_left_at_bound"] = r.pixelsLeftAtBound;
  j["trim_accuracy"] = {{"pixels", acc.pixels},
                        {"exact_pixels", cpu ? nlohmann::json(acc.exactPixels) : nlohmann::json(nullptr)},
                        {"flagged_pixels", acc.flaggedPixels},
                        {"wrong_pixels", cpu ? nlohmann::json(acc.wrongPixels) : nlohmann::json(nullptr)},
                        {"open_pixels", acc.openPixels},
                        {"colliding_pixels", acc.collidingPixels},
                        {"geometry_overflow", acc.geometryOverflow}};
}

// --png: the method's frame and its diff against the CPU reference's image.
void writeTrimFiles(const Options& a, const std::string& sceneName, const std::string& m, const tools::TrimRun& r,
                    const passes::TrimReference* cpu, nlohmann::json& j) {
  if (!a.pngDir.empty()) {
    std::filesystem::create_directories(a.pngDir);
    const auto dir = std::filesystem::path(a.pngDir);
    const std::string file = (dir / (sceneName + "_" + a.params.effect + "_" + m + ".png")).string();
    writePng(file, r.frame);
    j["png"] = file;
    if (cpu) {
      const std::string diff = (dir / (sceneName + "_" + a.params.effect + "_" + m + "_diff.png")).string();
      writePng(diff, diffImage(r.frame, cpu->image));
      j["diff_png"] = diff;
    }
  }
}

}  // namespace

// Trim / CSG / collide: every method with a trim variant against the CPU trim reference.
Configuration runTrimConfiguration(gpu::Context& ctx, const Scene& scene, const Options& a,
                                   const tools::BenchOptions& bo) {
  Configuration c;
  const TrimMode mode = a.params.effect == "trim"  ? TrimMode::Trim
                        : a.params.effect == "csg" ? TrimMode::Csg
                                                   : TrimMode::Collide;
  passes::SceneGpu sg(ctx, scene, bo.width, bo.height);
  std::optional<ClipPlane> clip = a.clip ? a.clip : scene.clip;
  if (clip && a.cap) clip->cap = true;
  if (a.cap && !clip) throw InputError("--cap", "needs a clip plane (--clip or the scene's \"clip\")");
  const passes::TrimSetup setup = passes::trimSetupFor(scene, sg, mode, a.trimRule, clip, a.ghost);
  std::unique_ptr<passes::ReferenceFrame> ref;
  std::unique_ptr<passes::TrimReference> cpu;
  if (a.accuracy) {
    ref = std::make_unique<passes::ReferenceFrame>(passes::captureReference(ctx, sg));
    cpu = std::make_unique<passes::TrimReference>(passes::trimReferenceOf(*ref, setup, sg.background()));
    c.reference = {{"fragments", ref->total()},
                   {"max_per_pixel", ref->maxPerPixel},
                   {"trim",
                    {{"shown_pixels", cpu->shownPixels},
                     {"cap_pixels", cpu->capPixels},
                     {"open_pixels", cpu->openPixels},
                     {"colliding_pixels", cpu->collidingPixels}}}};
    std::string rules;
    for (TrimRule r : setup.program.operandRule) rules += std::string(rules.empty() ? "" : ",") + trimRuleName(r);
    std::printf("reference: %llu fragments, max %u per pixel\n", static_cast<unsigned long long>(ref->total()),
                ref->maxPerPixel);
    std::printf("%s (rules %s%s): %llu pixels show a surface, %llu the cap, %llu open (w != 0 at the far end)",
                a.params.effect.c_str(), rules.c_str(),
                setup.clip.mode == ClipDepth::Mode::None ? ""
                : setup.clip.cap                         ? ", capped"
                                                         : ", clipped",
                static_cast<unsigned long long>(cpu->shownPixels), static_cast<unsigned long long>(cpu->capPixels),
                static_cast<unsigned long long>(cpu->openPixels));
    if (mode == TrimMode::Collide) {
      std::printf(", %llu colliding; pairs:", static_cast<unsigned long long>(cpu->collidingPixels));
      nlohmann::json pairs = nlohmann::json::array();
      for (const auto& [x, y] : cpu->collidingPairs) {
        std::printf(" %s-%s", scene.objects[x].name.c_str(), scene.objects[y].name.c_str());
        pairs.push_back({scene.objects[x].name, scene.objects[y].name});
      }
      if (cpu->collidingPairs.empty()) std::printf(" none");
      c.reference["trim"]["colliding_pairs"] = pairs;
    }
    std::printf("\n\n");
    if (!a.pngDir.empty())
      writePng((std::filesystem::path(a.pngDir) / (scene.name + "_" + a.params.effect + "_reference.png")).string(),
               cpu->image);
  }
  std::printf("%-14s %10s %22s %12s %8s %9s %9s %8s %8s %9s %8s\n", "method", "GPU ms", "(min..max)", "bytes held",
              "passes", "exact px", "flagged", "wrong", "open", "collide", "geom ovf");
  std::printf("%s\n", std::string(126, '-').c_str());
  std::vector<std::pair<std::string, double>> times;
  for (const std::string& m : a.methods) {
    nlohmann::json j{{"method", m}, {"effect", a.params.effect}};
    tools::TrimRun r;
    try {
      const std::string why = passes::unsupportedReason(passes::findMethod(m), ctx.features(), bo.params);
      if (!why.empty()) {
        std::printf("%-14s skipped: %s\n", m.c_str(), why.c_str());
        j["supported"] = false;
        j["skip_reason"] = why;
        c.methods.push_back(j);
        continue;
      }
      r = tools::runTrimOn(ctx, sg, m, bo, setup, cpu.get());
      // trim_2pass, and the peel variants with --trim-classify, classify only (Table 8.2):
      // their answer is checked against that quantity (passes/peel/trim_peel.h).
      if (ref && (m == "trim_2pass" || (bo.params.trimClassifyOnly && m.rfind("trim_", 0) == 0)))
        r.accuracy = tools::classifyAccuracy(r, *ref, setup);
    } catch (const DeviceLimitError& e) {
      std::printf("%-14s skipped: does not fit: %s\n", m.c_str(), e.what());
      j["supported"] = false;
      j["skip_reason"] = std::string("does not fit: ") + e.what();
      c.methods.push_back(j);
      continue;
    }
    if (!r.supported) {
      std::printf("%-14s skipped: no %s variant\n", m.c_str(), a.params.effect.c_str());
      j["supported"] = false;
      j["skip_reason"] = "no " + a.params.effect + " variant";
      c.methods.push_back(j);
      continue;
    }
    printTrimRow(m, r, cpu != nullptr);
    times.emplace_back(m, r.totalGpuMs.median);
    addTrimJson(j, r, cpu != nullptr);
    writeTrimFiles(a, scene.name, m, r, cpu.get(), j);
    if (cpu && r.accuracy.wrongPixels > 0) c.trimWrong = true;
    c.methods.push_back(j);
  }
  double base = 0;
  for (const auto& [m, t] : times)
    if (m == "ab_fixed") base = t;
  if (base > 0) {
    std::printf("\ntime ratios to ab_fixed (median total GPU ms, this run; thesis Table 8.3):\n");
    for (const auto& [m, t] : times) std::printf("%-14s  x%.2f\n", m.c_str(), t / base);
  }
  if (cpu)
    std::printf(
        "\nexact px: the shown primitive id (and the open / collide flags and pairs the method could tell)\n"
        "equals the CPU trim reference; flagged: the capture could not hold the pixel (drawn magenta);\n"
        "wrong: unflagged pixels that differ (must be 0)\n");
  return c;
}

}  // namespace strata::bench
