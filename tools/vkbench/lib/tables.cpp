#include "tables.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace strata::bench {

using tools::MethodResult;

std::string humanBytes(uint64_t b) {
  char buf[32];
  if (b >= (1ull << 20))
    std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(b) / (1 << 20));
  else
    std::snprintf(buf, sizeof buf, "%.1f KiB", static_cast<double>(b) / 1024.0);
  return buf;
}

int listMethods(gpu::Context& ctx) {
  std::printf("device: %s (%s)\n\n", ctx.deviceName().c_str(), ctx.driverInfo().c_str());
  std::printf("%-14s %-12s %-7s %-10s %-22s %-40s %s\n", "method", "family", "thesis", "passes", "memory/pixel",
              "capabilities", "on this device");
  for (const auto& m : passes::methodRegistry()) {
    std::string caps;
    auto add = [&](bool b, const char* n) {
      if (b) caps += std::string(caps.empty() ? "" : ",") + n;
    };
    add(m.caps.exact, "exact");
    add(m.caps.bounded, "bounded");
    add(m.caps.coplanarityAware, "coplanarity-aware");
    add(m.caps.culls, "culls");
    add(m.caps.needsInt64Atomics, "int64-atomics");
    add(m.caps.needsInterlock, "interlock");
    add(m.caps.needsConditionalRendering, "conditional-rendering");
    const std::string why = passes::unsupportedReason(m, ctx.features());
    std::printf("%-14s %-12s %-7s %-10s %-22s %-40s %s\n", m.name.c_str(), m.family.c_str(), m.thesis.c_str(),
                m.passes.c_str(), m.memory.c_str(), caps.c_str(),
                why.empty() ? "supported" : ("skipped: " + why).c_str());
  }
  std::printf("\ndevice features:\n");
  for (const auto& [name, on] : ctx.features().list()) std::printf("  %-30s %s\n", name.c_str(), on ? "yes" : "no");
  return 0;
}

void printRunHeader(const Scene& scene, const Options& o, gpu::Context& ctx) {
  const char* threads = std::getenv("LP_NUM_THREADS");
  std::printf("vkbench: scene '%s' (%zu objects, %zu triangles), %ux%u, %u frames (+%u warm-up)\n", scene.name.c_str(),
              scene.objects.size(), scene.triangleCount(), o.width, o.height, o.frames, o.warmup);
  std::printf("device: %s | driver: %s | LP_NUM_THREADS=%s\n", ctx.deviceName().c_str(), ctx.driverInfo().c_str(),
              threads ? threads : "(unset)");
  std::printf("GPU times are medians over the measured frames (min..max); on lavapipe they are CPU time.\n\n");
}

void printReference(const passes::ReferenceFrame& ref, const passes::Coplanarity& cop) {
  std::printf(
      "reference: %llu fragments (occlusion query agrees), max %u per pixel\n"
      "coplanarity: Cp = %.4f (%llu of %llu covered pixels), %llu coplanar fragments (max %u per pixel), "
      "Rh of f2b = %.4f\n\n",
      static_cast<unsigned long long>(ref.total()), ref.maxPerPixel, cop.cp(),
      static_cast<unsigned long long>(cop.coplanarPixels), static_cast<unsigned long long>(cop.coveredPixels),
      static_cast<unsigned long long>(cop.coplanarFragments), cop.maxPerPixel, cop.f2bHitRatio());
}

void printPassHeader() {
  std::printf("%-14s %-22s %12s %22s %12s\n", "method", "pass", "GPU ms", "(min..max)", "bytes held");
  std::printf("%s\n", std::string(86, '-').c_str());
}

void printMethodRows(const MethodResult& r, const Options& o) {
  const char* m = r.method.c_str();
  if (!r.supported) {
    std::printf("%-14s skipped: %s\n", m, r.skipReason.c_str());
    return;
  }
  // Peeling's unrolled iterations (<method>.it<i>.<kind>) print as one row per kind: the sum
  // over every copy, then over the iterations that ran and the mean per such iteration.
  for (const auto& p : tools::foldIterationPasses(r.passes, r.iterationsRun)) {
    char range[64];
    std::snprintf(range, sizeof range, "(%.3f..%.3f)", p.sumMs.min, p.sumMs.max);
    std::printf("%-14s %-22s %12.3f %22s%s", m, p.name.c_str(), p.sumMs.median, range,
                tools::isAnalysisPass(p.name) ? "  (analysis, not in total)" : "");
    if (p.copies > 1)
      std::printf("  sum of %u; %u ran: %.3f, %.3f per iteration", p.copies, p.ran, p.ranSumMs,
                  p.ran ? p.ranSumMs / p.ran : 0.0);
    std::printf("\n");
  }
  char range[64];
  std::snprintf(range, sizeof range, "(%.3f..%.3f)", r.totalGpuMs.min, r.totalGpuMs.max);
  std::printf("%-14s %-22s %12.3f %22s %12s\n", m, "total", r.totalGpuMs.median, range,
              humanBytes(r.bytesHeld).c_str());
  if (r.keptLayerBytes)
    std::printf("%-14s of which %s are vkbench's pool of kept layers (--pool), not the method's\n", m,
                humanBytes(r.keptLayerBytes).c_str());
  if (r.geometryPassesRun) {
    std::printf("%-14s geometry passes run: %u", m, r.geometryPassesRun);
    if (r.layersPeeled) std::printf(" (%u iterations peeled)", r.layersPeeled);
    if (o.params.culling) std::printf(", culling skipped %u object draws", r.culledObjectIterations);
    if (r.pixelsLeftAtBound)
      std::printf(" -- reached --max-passes %u: %u pixels were still peeling (deeper layers may be missing)",
                  o.params.maxPasses, r.pixelsLeftAtBound);
    std::printf("\n");
  }
}

void printAccuracyTable(const std::vector<MethodResult>& results, uint64_t referenceFragments, const Options& o) {
  std::printf("\naccuracy against the exact reference (%llu fragments):\n",
              static_cast<unsigned long long>(referenceFragments));
  std::printf("%-14s %8s %8s %10s %10s %11s %8s %9s %10s %12s %12s %7s\n", "method", "Rh", "Rr", "exact px", "geom ovf",
              "resolve ovf", "OIT max", "OIT RMSE", "OIT PSNR", "storage", "needed", "x need");
  for (const auto& r : results) {
    if (!r.supported) continue;
    const auto& acc = r.accuracy;
    char psnr[32];
    if (std::isinf(acc.transparencyError.psnr))
      std::snprintf(psnr, sizeof psnr, "inf");
    else
      std::snprintf(psnr, sizeof psnr, "%.2f dB", acc.transparencyError.psnr);
    char exact[32];
    if (acc.listsCompared)
      std::snprintf(exact, sizeof exact, "%.2f%%",
                    100.0 * double(acc.exactPixels) / double(std::max<uint64_t>(acc.pixels, 1)));
    else
      std::snprintf(exact, sizeof exact, "-");  // composited pass by pass: no lists kept
    // The image columns measure transparency: "-" when the frame is another effect.
    const bool oit = o.params.effect == "oit";
    char maxDiff[16], rmse[16];
    std::snprintf(maxDiff, sizeof maxDiff, "%d", acc.transparencyError.maxChannelDifference);
    std::snprintf(rmse, sizeof rmse, "%.3f", acc.transparencyError.rmse);
    char right[16];
    if (acc.listsCompared)
      std::snprintf(right, sizeof right, "%.4f", acc.rightRatio);
    else
      std::snprintf(right, sizeof right, "-");
    char ratio[16];
    std::snprintf(ratio, sizeof ratio, "%.3f", acc.bytesNeeded ? double(r.storageBytes()) / double(acc.bytesNeeded) : 0.0);
    std::printf("%-14s %8.4f %8s %10s %10llu %11llu %8s %9s %10s %12s %12s %7s\n", r.method.c_str(), acc.hitRatio, right,
                exact, static_cast<unsigned long long>(acc.geometryOverflow),
                static_cast<unsigned long long>(acc.resolveOverflow), oit ? maxDiff : "-", oit ? rmse : "-",
                oit ? psnr : "-", humanBytes(r.storageBytes()).c_str(), humanBytes(acc.bytesNeeded).c_str(),
                acc.bytesNeeded ? ratio : "-");
  }
}

void printTimeRatios(const std::vector<MethodResult>& results) {
  // Within this run only (lavapipe times are CPU times: only ratios compare).
  const MethodResult *base = nullptr, *zb = nullptr;
  for (const auto& r : results) {
    if (r.method == "ab_fixed" && r.supported) base = &r;
    if (r.method == "zbuffer" && r.supported) zb = &r;
  }
  if (!base && !zb) return;
  std::printf("\ntime ratios (median total GPU ms, this run):\n");
  for (const auto& r : results) {
    if (!r.supported) continue;
    std::printf("%-14s", r.method.c_str());
    if (base) std::printf("  x%.2f of ab_fixed", r.totalGpuMs.median / base->totalGpuMs.median);
    if (zb) std::printf("  x%.2f of zbuffer", r.totalGpuMs.median / zb->totalGpuMs.median);
    std::printf("\n");
  }
}

void printSweepLine(const SweepPoint& p, const std::vector<MethodResult>& results, const passes::Coplanarity& cop,
                    bool accuracy) {
  std::printf("%-12s", p.label.c_str());
  for (const auto& r : results)
    if (r.supported)
      std::printf("  %s %.2f ms%s", r.method.c_str(), r.totalGpuMs.median,
                  r.pixelsLeftAtBound ? " (reached --max-passes)" : "");
    else
      std::printf("  %s skipped", r.method.c_str());
  if (accuracy) std::printf("  (scene Cp %.3f, Rh of f2b %.3f)", cop.cp(), cop.f2bHitRatio());
  std::printf("\n");
}

}  // namespace strata::bench
