// vkbench: compares multi-fragment methods side by side on one scene, in one process.
//   vkbench [--scene FILE|builtin:NAME] [--methods a,b,...] [--size WxH] [--frames N]
//           [--warmup N] [--json FILE] [--png DIR] [--dot DIR] [--device SUBSTRING]
//           [--validation] [--list]
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench.h"
#include "core/error.h"

namespace {

using strata::InputError;

struct Args {
  std::string scene = "builtin:default";
  std::vector<std::string> methods{"zbuffer"};
  uint32_t width = 1024, height = 768;
  uint32_t frames = 5, warmup = 1;
  std::string json, pngDir, dotDir, device;
  bool validation = false, list = false, accuracy = true;
  strata::passes::MethodParams params;
};

void usage() {
  std::printf(
      "usage: vkbench [options]\n"
      "  --scene FILE|builtin:NAME  scene file (JSON) or a built-in scene (default: builtin:default)\n"
      "  --methods a,b,...          methods to compare (default: zbuffer; --list shows all)\n"
      "  --size WxH                 viewport (default 1024x768)\n"
      "  --frames N                 measured frames, median reported (default 5)\n"
      "  --warmup N                 unmeasured frames first (default 1)\n"
      "  --k K --slots N --counters S  method parameters (k-buffer depth, A-buffer slots, S-buffer counters)\n"
      "  --json FILE                write all results as JSON\n"
      "  --png DIR                  write each method's frame as DIR/<scene>_<method>.png\n"
      "  --dot DIR                  write each method's compiled graph as DIR/<method>.dot\n"
      "  --device SUBSTRING         pick the Vulkan device by name (also $STRATA_DEVICE)\n"
      "  --validation               enable the Khronos validation layer\n"
      "  --no-accuracy              skip the exact reference and the accuracy columns\n"
      "  --pool N                   ab_linked: node pool for N fragments per pixel (default 8)\n"
      "  --max-resolve N            longest per-pixel list a resolve sorts (default 256)\n"
      "  --list                     list the methods, their capabilities and device support\n");
}

uint32_t parseCount(const std::string& opt, const std::string& v, uint32_t lo, uint32_t hi) {
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || v[0] == '-' || n < lo || n > hi)
    throw InputError(opt, "expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got '" + v + "'");
  return static_cast<uint32_t>(n);
}

Args parseArgs(int argc, char** argv) {
  Args a;
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc) throw InputError(argv[i], "needs a value");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    const std::string o = argv[i];
    if (o == "--help" || o == "-h") {
      usage();
      std::exit(0);
    } else if (o == "--scene") a.scene = value(i);
    else if (o == "--methods") {
      a.methods.clear();
      std::stringstream ss(value(i));
      for (std::string m; std::getline(ss, m, ',');)
        if (!m.empty()) a.methods.push_back(m);
      if (a.methods.empty()) throw InputError("--methods", "no method named");
      for (const auto& m : a.methods) strata::passes::findMethod(m);  // unknown names fail early
    } else if (o == "--size") {
      const std::string v = value(i);
      const size_t x = v.find('x');
      if (x == std::string::npos) throw InputError("--size", "expected WxH, got '" + v + "'");
      a.width = parseCount("--size", v.substr(0, x), 1, 65536);
      a.height = parseCount("--size", v.substr(x + 1), 1, 65536);
    } else if (o == "--frames") a.frames = parseCount(o, value(i), 1, 100000);
    else if (o == "--warmup") a.warmup = parseCount(o, value(i), 0, 100000);
    else if (o == "--k") a.params.k = parseCount(o, value(i), 1, 1024);
    else if (o == "--slots") a.params.slots = parseCount(o, value(i), 1, 4096);
    else if (o == "--counters") a.params.counters = parseCount(o, value(i), 1, 4096);
    else if (o == "--json") a.json = value(i);
    else if (o == "--png") a.pngDir = value(i);
    else if (o == "--dot") a.dotDir = value(i);
    else if (o == "--device") a.device = value(i);
    else if (o == "--validation") a.validation = true;
    else if (o == "--no-accuracy") a.accuracy = false;
    else if (o == "--pool") a.params.poolPerPixel = parseCount(o, value(i), 1, 4096);
    else if (o == "--max-resolve") a.params.maxResolve = parseCount(o, value(i), 1, 1024);
    else if (o == "--list") a.list = true;
    else throw InputError(o, "unknown option (see --help)");
  }
  return a;
}

std::string humanBytes(uint64_t b) {
  char buf[32];
  if (b >= (1ull << 20)) std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(b) / (1 << 20));
  else std::snprintf(buf, sizeof buf, "%.1f KiB", static_cast<double>(b) / 1024.0);
  return buf;
}

int listMethods(strata::gpu::Context& ctx) {
  std::printf("device: %s (%s)\n\n", ctx.deviceName().c_str(), ctx.driverInfo().c_str());
  std::printf("%-14s %-12s %-7s %-10s %-22s %-40s %s\n", "method", "family", "thesis", "passes", "memory/pixel",
              "capabilities", "on this device");
  for (const auto& m : strata::passes::methodRegistry()) {
    std::string caps;
    auto add = [&](bool b, const char* n) {
      if (b) caps += std::string(caps.empty() ? "" : ",") + n;
    };
    add(m.caps.exact, "exact");
    add(m.caps.bounded, "bounded");
    add(m.caps.coplanarityAware, "coplanarity-aware");
    add(m.caps.needsInt64Atomics, "int64-atomics");
    add(m.caps.needsInterlock, "interlock");
    add(m.caps.needsConditionalRendering, "conditional-rendering");
    const std::string why = strata::passes::unsupportedReason(m, ctx.features());
    std::printf("%-14s %-12s %-7s %-10s %-22s %-40s %s\n", m.name.c_str(), m.family.c_str(), m.thesis.c_str(),
                m.passes.c_str(), m.memory.c_str(), caps.c_str(), why.empty() ? "supported" : ("skipped: " + why).c_str());
  }
  std::printf("\ndevice features:\n");
  for (const auto& [name, on] : ctx.features().list()) std::printf("  %-30s %s\n", name.c_str(), on ? "yes" : "no");
  return 0;
}

int run(int argc, char** argv) {
  const Args a = parseArgs(argc, argv);
  strata::gpu::ContextOptions co;
  co.validation = a.validation;
  co.deviceSubstring = a.device;
  strata::gpu::Context ctx(co);
  if (a.list) return listMethods(ctx);

  const float aspect = static_cast<float>(a.width) / static_cast<float>(a.height);
  strata::Scene scene = a.scene.rfind("builtin:", 0) == 0 ? strata::builtinScene(a.scene.substr(8), aspect)
                                                          : strata::loadScene(a.scene);
  const char* threads = std::getenv("LP_NUM_THREADS");
  std::printf("vkbench: scene '%s' (%zu objects, %zu triangles), %ux%u, %u frames (+%u warm-up)\n", scene.name.c_str(),
              scene.objects.size(), scene.triangleCount(), a.width, a.height, a.frames, a.warmup);
  std::printf("device: %s | driver: %s | LP_NUM_THREADS=%s\n", ctx.deviceName().c_str(), ctx.driverInfo().c_str(),
              threads ? threads : "(unset)");
  std::printf("GPU times are medians over the measured frames (min..max); on lavapipe they are CPU time.\n\n");

  strata::tools::BenchOptions bo;
  bo.width = a.width;
  bo.height = a.height;
  bo.frames = a.frames;
  bo.warmup = a.warmup;
  bo.params = a.params;

  nlohmann::json out{{"tool", "vkbench"},
                     {"device", ctx.deviceName()},
                     {"driver", ctx.driverInfo()},
                     {"LP_NUM_THREADS", threads ? nlohmann::json(threads) : nlohmann::json(nullptr)},
                     {"validation", a.validation},
                     {"scene",
                      {{"name", scene.name},
                       {"source", scene.source},
                       {"objects", scene.objects.size()},
                       {"triangles", scene.triangleCount()}}},
                     {"width", a.width},
                     {"height", a.height},
                     {"frames", a.frames},
                     {"warmup", a.warmup},
                     {"params", {{"k", a.params.k}, {"slots", a.params.slots}, {"counters", a.params.counters}}}};
  nlohmann::json methods = nlohmann::json::array();

  std::unique_ptr<strata::passes::ReferenceFrame> ref;
  if (a.accuracy) {
    ref = std::make_unique<strata::passes::ReferenceFrame>(strata::tools::referenceFor(ctx, scene, bo));
    std::printf("reference: %llu fragments (occlusion query agrees), max %u per pixel\n\n",
                static_cast<unsigned long long>(ref->total()), ref->maxPerPixel);
    out["reference"] = {{"fragments", ref->total()}, {"max_per_pixel", ref->maxPerPixel}};
  }
  std::vector<strata::tools::MethodResult> results;

  std::printf("%-14s %-22s %12s %22s %12s\n", "method", "pass", "GPU ms", "(min..max)", "bytes held");
  std::printf("%s\n", std::string(86, '-').c_str());
  for (const std::string& m : a.methods) {
    try {
      results.push_back(strata::tools::runMethod(ctx, scene, m, bo, ref.get()));
    } catch (const strata::DeviceLimitError& e) {
      // A method that cannot fit on this device says so; the others still run.
      strata::tools::MethodResult skipped;
      skipped.method = m;
      skipped.supported = false;
      skipped.skipReason = std::string("does not fit: ") + e.what();
      results.push_back(skipped);
    }
    const strata::tools::MethodResult& r = results.back();
    methods.push_back(strata::tools::toJson(r));
    if (!r.supported) {
      std::printf("%-14s skipped: %s\n", m.c_str(), r.skipReason.c_str());
      continue;
    }
    for (const auto& p : r.passes) {
      char range[64];
      std::snprintf(range, sizeof range, "(%.3f..%.3f)", p.gpuMs.min, p.gpuMs.max);
      std::printf("%-14s %-22s %12.3f %22s\n", m.c_str(), p.name.c_str(), p.gpuMs.median, range);
    }
    char range[64];
    std::snprintf(range, sizeof range, "(%.3f..%.3f)", r.totalGpuMs.min, r.totalGpuMs.max);
    std::printf("%-14s %-22s %12.3f %22s %12s\n", m.c_str(), "total (w/o readback)", r.totalGpuMs.median, range,
                humanBytes(r.bytesHeld).c_str());
    std::printf("%-14s %-22s %12.3f\n", m.c_str(), "CPU wall per frame", r.cpuWallMs.median);
    if (!a.pngDir.empty()) {
      const std::string file = (std::filesystem::path(a.pngDir) / (scene.name + "_" + m + ".png")).string();
      strata::writePng(file, r.frame);
      std::printf("%-14s frame -> %s\n", m.c_str(), file.c_str());
      methods.back()["png"] = file;
    }
    if (!a.dotDir.empty()) {
      std::filesystem::create_directories(a.dotDir);
      const std::string file = (std::filesystem::path(a.dotDir) / (m + ".dot")).string();
      std::ofstream(file) << r.dot;
      methods.back()["dot"] = file;
    }
  }
  if (ref) {
    std::printf("\naccuracy against the exact reference (%llu fragments):\n",
                static_cast<unsigned long long>(ref->total()));
    std::printf("%-14s %8s %10s %10s %10s %8s %9s %10s %12s %12s\n", "method", "Rh", "exact px", "geom ovf",
                "resolve ovf", "OIT max", "OIT RMSE", "OIT PSNR", "allocated", "needed");
    for (const auto& r : results) {
      if (!r.supported) continue;
      const auto& acc = r.accuracy;
      char psnr[32];
      if (std::isinf(acc.transparencyError.psnr)) std::snprintf(psnr, sizeof psnr, "inf");
      else std::snprintf(psnr, sizeof psnr, "%.2f dB", acc.transparencyError.psnr);
      std::printf("%-14s %8.4f %9.2f%% %10llu %10llu %8d %9.3f %10s %12s %12s\n", r.method.c_str(), acc.hitRatio,
                  100.0 * double(acc.exactPixels) / double(std::max<uint64_t>(acc.pixels, 1)),
                  static_cast<unsigned long long>(acc.geometryOverflow),
                  static_cast<unsigned long long>(acc.resolveOverflow), acc.transparencyError.maxChannelDifference,
                  acc.transparencyError.rmse, psnr, humanBytes(r.bytesHeld).c_str(), humanBytes(acc.bytesNeeded).c_str());
    }
    // Time ratios within this run (lavapipe times are CPU times: only ratios compare).
    const strata::tools::MethodResult* base = nullptr;
    const strata::tools::MethodResult* zb = nullptr;
    for (const auto& r : results) {
      if (r.method == "ab_fixed" && r.supported) base = &r;
      if (r.method == "zbuffer" && r.supported) zb = &r;
    }
    if (base || zb) {
      std::printf("\ntime ratios (median total GPU ms):\n");
      for (const auto& r : results) {
        if (!r.supported) continue;
        std::printf("%-14s", r.method.c_str());
        if (base) std::printf("  x%.2f of ab_fixed", r.totalGpuMs.median / base->totalGpuMs.median);
        if (zb) std::printf("  x%.2f of zbuffer", r.totalGpuMs.median / zb->totalGpuMs.median);
        std::printf("\n");
      }
    }
  }
  out["methods"] = methods;
  if (a.validation) {
    out["validation_messages"] = ctx.problemCount();
    std::printf("\nvalidation: %u warnings/errors\n", ctx.problemCount());
  }
  if (!a.json.empty()) {
    const auto parent = std::filesystem::path(a.json).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    std::ofstream f(a.json);
    if (!f) throw InputError(a.json, "cannot write the JSON file");
    f << out.dump(2) << "\n";
    std::printf("results -> %s\n", a.json.c_str());
  }
  return a.validation && ctx.problemCount() ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const strata::Error& e) {
    std::fprintf(stderr, "vkbench: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vkbench: internal error: %s\n", e.what());
    return 3;
  }
}
