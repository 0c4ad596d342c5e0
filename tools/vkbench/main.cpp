// vkbench: compares multi-fragment methods side by side on one scene, in one process.
//   vkbench [--scene FILE|builtin:NAME] [--methods a,b,...] [--size WxH] [--frames N]
//           [--warmup N] [--json FILE] [--png DIR] [--dot DIR] [--device SUBSTRING]
//           [--validation] [--list]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench.h"
#include "frame_bench.h"
#include "charts.h"
#include "common/fragment_capture.h"
#include "core/error.h"
#include "scene/camera_spec.h"
#include "core/output_path.h"

namespace {

using strata::InputError;

struct Args {
  std::string scene = "builtin:default";
  std::string camera;  // --camera SPEC (scene/camera_spec.h): overrides the scene's camera
  std::vector<std::string> methods{"zbuffer"};
  uint32_t width = 1024, height = 768;
  uint32_t frames = 5, warmup = 1;
  std::string json, pngDir, dotDir, device, csv, chartsDir, sweep;
  bool validation = false, list = false, accuracy = true;
  strata::passes::MethodParams params;
  // Trim / CSG / collide (thesis ch. 8): the rule of --effect trim:RULE, --clip, --cap, --ghost.
  std::optional<strata::TrimRule> trimRule;
  std::optional<strata::ClipPlane> clip;
  bool cap = false;
  float ghost = 0.0f;
  // Issue 13: --methods auto's requirement and budget (default: the scene's "frame"), --scene-frame.
  std::optional<strata::AccuracyRequirement> accuracyReq;
  std::optional<uint64_t> budget;
  bool frame = false;
};

bool isTrimEffect(const std::string& e) { return e == "trim" || e == "csg" || e == "collide"; }

void usage() {
  std::printf(
      "usage: vkbench [options]\n"
      "  --scene FILE|builtin:NAME  scene file (JSON) or a built-in scene (default: builtin:default)\n"
      "  --camera SPEC              eye=x,y,z;target=x,y,z;up=x,y,z;fovy=D;near=N;far=F replaces the\n"
      "                             scene's camera (fields left out keep it); @FILE reads it from FILE\n"
      "                             (strata-view --camera-out)\n"
      "  --methods a,b,...          methods to compare (default: zbuffer; --list shows all); auto: chosen\n"
      "                             from GPU-measured scene statistics and this device's cost model\n"
      "  --accuracy REQ             auto's requirement: exact, k-nearest:K, approximate:E (default: the\n"
      "                             scene's \"frame\".\"accuracy\", else exact)\n"
      "  --budget MIB               auto's memory budget (default: the scene's, else none)\n"
      "  --scene-frame              build the scene-driven frame (passes/frame) and a fixed-method frame;\n"
      "                             the capture is auto or the one method of --methods\n"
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
      "  --pool N                   ab_linked, peeling: node pool for N fragments per pixel (default 8)\n"
      "  --max-resolve N            longest per-pixel list a resolve sorts (default 256)\n"
      "  --max-passes N             depth peeling: the bound on geometry passes (default 64)\n"
      "  --culling                  depth peeling: skip completely peeled objects (thesis 6.4)\n"
      "  --peel-composite           depth peeling: composite transparency pass by pass, keep no layers\n"
      "  --coplanar-slots N         f2b_fp, dual_fp, f2b_kb: coplanar fragments per layer (default 4)\n"
      "  --buckets N                bun, bun_ll: depth buckets per pixel (default 8 / 5)\n"
      "  --list                     list the methods, their capabilities and device support\n"
      "  --sweep KIND[:v1,v2,..]    repeat over resolution (WxH values), counters (S), density (pd,\n"
      "                             synthetic scene only) or zoom (camera distance divided by the\n"
      "                             value: sparse to dense), k, or the synthetic scene's n, tess, order,\n"
      "                             coplanarity (its cp: share of pixels with exact coplanar copies);\n"
      "                             culling (builtin:peelstack: front=N objects, culling off and on);\n"
      "                             default values when none are given\n"
      "  --csv FILE                 write one row per (sweep point, method)\n"
      "  --charts DIR               write accuracy-vs-time and memory charts (SVG); with --sweep also\n"
      "                             time and memory over the sweep points\n"
      "  --effect E                 what the fragment methods resolve to: oit (default), layer:N (the\n"
      "                             N-th nearest layer), heat:N (depth complexity, red at N), coplanar\n"
      "                             (per-pixel coplanar fragment count, thesis Fig. 6.9 palette),\n"
      "                             trim[:parity|positive|border] (self-trimming, thesis 8.1.2; the rule\n"
      "                             overrides the scene's), csg (the scene's CSG expression), collide\n"
      "                             (interference of the objects' interiors): accuracy against the CPU\n"
      "                             trim reference (exact pick per pixel)\n"
      "  --clip PX,PY,PZ,NX,NY,NZ    trim effects: clip by the plane through P with normal N (the side N\n"
      "                             points into is cut), replacing the scene's \"clip\"\n"
      "  --cap                       trim effects: cap the clipped solid (with --clip or the scene's plane)\n"
      "  --ghost A                   trim, csg: draw the trimmed surface in front with opacity A\n"
      "  --trim-classify             trim_f2b, trim_dual: classification only (thesis Table 8.2: the cap or\n"
      "                             the nearest fragment behind the plane, no walk to the boundary)\n");
}

uint32_t parseCount(const std::string& opt, const std::string& v, uint32_t lo, uint32_t hi) {
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || v[0] == '-' || n < lo || n > hi)
    throw InputError(opt,
                     "expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got '" + v + "'");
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
    } else if (o == "--scene")
      a.scene = value(i);
    else if (o == "--camera")
      a.camera = value(i);
    else if (o == "--methods") {
      a.methods.clear();
      std::stringstream ss(value(i));
      for (std::string m; std::getline(ss, m, ',');)
        if (!m.empty()) a.methods.push_back(m);
      if (a.methods.empty()) throw InputError("--methods", "no method named");
      for (const auto& m : a.methods)
        if (m != "auto") strata::passes::findMethod(m);  // unknown names fail early
    } else if (o == "--size") {
      const std::string v = value(i);
      const size_t x = v.find('x');
      if (x == std::string::npos) throw InputError("--size", "expected WxH, got '" + v + "'");
      a.width = parseCount("--size", v.substr(0, x), 1, 65536);
      a.height = parseCount("--size", v.substr(x + 1), 1, 65536);
    } else if (o == "--frames")
      a.frames = parseCount(o, value(i), 1, 100000);
    else if (o == "--warmup")
      a.warmup = parseCount(o, value(i), 0, 100000);
    else if (o == "--k")
      a.params.k = parseCount(o, value(i), 1, 1024);
    else if (o == "--slots")
      a.params.slots = parseCount(o, value(i), 1, 4096);
    else if (o == "--counters")
      a.params.counters = parseCount(o, value(i), 1, 4096);
    else if (o == "--json")
      a.json = value(i);
    else if (o == "--png")
      a.pngDir = value(i);
    else if (o == "--dot")
      a.dotDir = value(i);
    else if (o == "--device")
      a.device = value(i);
    else if (o == "--validation")
      a.validation = true;
    else if (o == "--no-accuracy")
      a.accuracy = false;
    else if (o == "--pool")
      a.params.poolPerPixel = parseCount(o, value(i), 1, 4096);
    else if (o == "--max-resolve")
      a.params.maxResolve = parseCount(o, value(i), 1, 1024);
    else if (o == "--max-passes")
      a.params.maxPasses = parseCount(o, value(i), 1, 1024);
    else if (o == "--culling")
      a.params.culling = true;
    else if (o == "--peel-composite")
      a.params.peelComposite = true;
    else if (o == "--coplanar-slots")
      a.params.coplanarSlots = parseCount(o, value(i), 1, 64);
    else if (o == "--buckets")
      a.params.buckets = parseCount(o, value(i), 1, 64);
    else if (o == "--list")
      a.list = true;
    else if (o == "--sweep")
      a.sweep = value(i);
    else if (o == "--effect") {
      const std::string v = value(i);
      const size_t colon = v.find(':');
      a.params.effect = v.substr(0, colon);
      if (a.params.effect == "trim" && colon != std::string::npos)
        a.trimRule = strata::trimRuleFromName(v.substr(colon + 1), "--effect");
      else if (colon != std::string::npos && isTrimEffect(a.params.effect))
        throw InputError("--effect", a.params.effect + " takes no ':' parameter (the rules are the scene's)");
      else if (colon != std::string::npos)
        a.params.layer = parseCount("--effect", v.substr(colon + 1), 0, 1u << 20);
      else if (a.params.effect == "heat")
        a.params.layer = 16;
      strata::passes::effectFromName(a.params.effect);  // unknown names fail early
    } else if (o == "--clip") {
      const std::string v = value(i);
      std::stringstream ss(v);
      std::vector<float> f;
      for (std::string x; std::getline(ss, x, ',');) {
        char* end = nullptr;
        const float y = std::strtof(x.c_str(), &end);
        if (x.empty() || *end || !std::isfinite(y)) throw InputError("--clip", "expected six numbers, got '" + v + "'");
        f.push_back(y);
      }
      if (f.size() != 6) throw InputError("--clip", "expected PX,PY,PZ,NX,NY,NZ (six numbers), got '" + v + "'");
      a.clip = strata::ClipPlane{{f[0], f[1], f[2]}, {f[3], f[4], f[5]}, false};
      if (a.clip->normal == glm::vec3(0.0f)) throw InputError("--clip", "the clip plane's normal is zero");
    } else if (o == "--cap")
      a.cap = true;
    else if (o == "--trim-classify")
      a.params.trimClassifyOnly = true;
    else if (o == "--ghost") {
      const std::string v = value(i);
      char* end = nullptr;
      a.ghost = std::strtof(v.c_str(), &end);
      if (v.empty() || *end || !(a.ghost >= 0.0f && a.ghost <= 1.0f))
        throw InputError("--ghost", "expected an opacity in [0, 1], got '" + v + "'");
    } else if (o == "--accuracy") {
      a.accuracyReq = strata::parseAccuracy(value(i), "--accuracy", "requirement");
    } else if (o == "--budget") {
      const std::string v = value(i);
      char* end = nullptr;
      const double mib = std::strtod(v.c_str(), &end);
      if (v.empty() || *end || !(mib > 0 && mib <= 1048576))
        throw InputError("--budget", "expected MiB in (0, 1048576], got '" + v + "'");
      a.budget = static_cast<uint64_t>(mib * 1048576.0);
    } else if (o == "--scene-frame") {
      a.frame = true;
    } else if (o == "--csv")
      a.csv = value(i);
    else if (o == "--charts")
      a.chartsDir = value(i);
    else
      throw InputError(o, "unknown option (see --help)");
  }
  if ((a.clip || a.cap || a.ghost > 0.0f) && !isTrimEffect(a.params.effect))
    throw InputError(a.clip ? "--clip" : a.cap ? "--cap" : "--ghost", "needs --effect trim, csg or collide");
  return a;
}

std::string humanBytes(uint64_t b) {
  char buf[32];
  if (b >= (1ull << 20))
    std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(b) / (1 << 20));
  else
    std::snprintf(buf, sizeof buf, "%.1f KiB", static_cast<double>(b) / 1024.0);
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
    add(m.caps.culls, "culls");
    add(m.caps.needsInt64Atomics, "int64-atomics");
    add(m.caps.needsInterlock, "interlock");
    add(m.caps.needsConditionalRendering, "conditional-rendering");
    const std::string why = strata::passes::unsupportedReason(m, ctx.features());
    std::printf("%-14s %-12s %-7s %-10s %-22s %-40s %s\n", m.name.c_str(), m.family.c_str(), m.thesis.c_str(),
                m.passes.c_str(), m.memory.c_str(), caps.c_str(),
                why.empty() ? "supported" : ("skipped: " + why).c_str());
  }
  std::printf("\ndevice features:\n");
  for (const auto& [name, on] : ctx.features().list()) std::printf("  %-30s %s\n", name.c_str(), on ? "yes" : "no");
  return 0;
}

using strata::tools::MethodResult;

// One configuration (scene, size, parameters): the reference, every method, both tables.
struct Configuration {
  std::vector<MethodResult> results;
  nlohmann::json methods = nlohmann::json::array();
  nlohmann::json reference;
  strata::passes::Coplanarity coplanarity;  // of the reference (zero without --no-accuracy)
};

Configuration runConfiguration(strata::gpu::Context& ctx, const strata::Scene& scene, const Args& a,
                               const strata::tools::BenchOptions& bo, bool quiet) {
  Configuration c;
  std::unique_ptr<strata::passes::ReferenceFrame> ref;
  strata::ImageRGBA8 refImage;
  if (a.accuracy) {
    ref = std::make_unique<strata::passes::ReferenceFrame>(strata::tools::referenceFor(ctx, scene, bo));
    c.coplanarity = strata::passes::coplanarityOf(*ref);
    const strata::passes::Coplanarity& cop = c.coplanarity;
    c.reference = {{"fragments", ref->total()},
                   {"max_per_pixel", ref->maxPerPixel},
                   {"coplanarity",
                    {{"cp", cop.cp()},
                     {"f2b_hit_ratio", cop.f2bHitRatio()},
                     {"covered_pixels", cop.coveredPixels},
                     {"coplanar_pixels", cop.coplanarPixels},
                     {"coplanar_fragments", cop.coplanarFragments},
                     {"max_coplanar_per_pixel", cop.maxPerPixel}}}};
    if (!quiet)
      std::printf(
          "reference: %llu fragments (occlusion query agrees), max %u per pixel\n"
          "coplanarity: Cp = %.4f (%llu of %llu covered pixels), %llu coplanar fragments (max %u per pixel), "
          "Rh of f2b = %.4f\n\n",
          static_cast<unsigned long long>(ref->total()), ref->maxPerPixel, cop.cp(),
          static_cast<unsigned long long>(cop.coplanarPixels), static_cast<unsigned long long>(cop.coveredPixels),
          static_cast<unsigned long long>(cop.coplanarFragments), cop.maxPerPixel, cop.f2bHitRatio());
    // The reference image of the chosen effect, drawn on the CPU from the exact lists: the
    // composite, the layer view, the heat map or the coplanarity map (issue 18: layer and
    // heat used to be diffed against the composite, so every right pixel showed as wrong).
    refImage = strata::passes::referenceEffectImage(*ref, a.params.effect, a.params.layer, scene.background);
    if (!a.pngDir.empty())
      strata::writePng((std::filesystem::path(a.pngDir) / (scene.name + "_reference.png")).string(), refImage);
  }
  if (!quiet) {
    std::printf("%-14s %-22s %12s %22s %12s\n", "method", "pass", "GPU ms", "(min..max)", "bytes held");
    std::printf("%s\n", std::string(86, '-').c_str());
  }
  const strata::AccuracyRequirement req = a.accuracyReq.value_or(scene.frame.accuracy);
  for (const std::string& m : a.methods) {
    try {
      if (m == "auto") {
        auto ar = strata::tools::runAuto(ctx, scene, bo, req, a.budget.value_or(scene.frame.memoryBudget), ref.get());
        std::printf("%s\n", ar.choice.line.c_str());
        ar.result.method = "auto";
        c.results.push_back(ar.result);
        c.methods.push_back(strata::tools::toJson(ar));
        if (!c.results.back().supported) continue;
      } else {
        c.results.push_back(strata::tools::runMethod(ctx, scene, m, bo, ref.get()));
      }
    } catch (const strata::DeviceLimitError& e) {
      // A method that cannot fit on this device says so; the others still run.
      MethodResult skipped;
      skipped.method = m;
      skipped.supported = false;
      skipped.skipReason = std::string("does not fit: ") + e.what();
      c.results.push_back(skipped);
    }
    const MethodResult& r = c.results.back();
    if (m != "auto") c.methods.push_back(strata::tools::toJson(r));
    if (!r.supported) {
      std::printf("%-14s skipped: %s\n", m.c_str(), r.skipReason.c_str());
      continue;
    }
    if (!a.pngDir.empty()) {
      const std::string file = (std::filesystem::path(a.pngDir) / (scene.name + "_" + m + ".png")).string();
      strata::writePng(file, r.frame);
      c.methods.back()["png"] = file;
      if (ref && r.frame.width == refImage.width && r.frame.height == refImage.height) {
        const std::string diff = (std::filesystem::path(a.pngDir) / (scene.name + "_" + m + "_diff.png")).string();
        strata::writePng(diff, strata::diffImage(r.frame, refImage));
        c.methods.back()["diff_png"] = diff;
      }
    }
    if (!a.dotDir.empty()) {
      std::filesystem::create_directories(a.dotDir);
      const std::string file = (std::filesystem::path(a.dotDir) / (m + ".dot")).string();
      std::ofstream(file) << r.dot;
      c.methods.back()["dot"] = file;
    }
    if (quiet) continue;
    for (const auto& p : r.passes) {
      char range[64];
      std::snprintf(range, sizeof range, "(%.3f..%.3f)", p.gpuMs.min, p.gpuMs.max);
      std::printf("%-14s %-22s %12.3f %22s%s\n", m.c_str(), p.name.c_str(), p.gpuMs.median, range,
                  strata::tools::isAnalysisPass(p.name) ? "  (analysis, not in total)" : "");
    }
    char range[64];
    std::snprintf(range, sizeof range, "(%.3f..%.3f)", r.totalGpuMs.min, r.totalGpuMs.max);
    std::printf("%-14s %-22s %12.3f %22s %12s\n", m.c_str(), "total", r.totalGpuMs.median, range,
                humanBytes(r.bytesHeld).c_str());
    if (r.geometryPassesRun) {
      std::printf("%-14s geometry passes run: %u", m.c_str(), r.geometryPassesRun);
      if (r.layersPeeled) std::printf(" (%u iterations peeled)", r.layersPeeled);
      if (a.params.culling) std::printf(", culling skipped %u object draws", r.culledObjectIterations);
      if (r.pixelsLeftAtBound)
        std::printf(" -- reached --max-passes %u: %u pixels were still peeling (deeper layers may be missing)",
                    a.params.maxPasses, r.pixelsLeftAtBound);
      std::printf("\n");
    }
  }
  if (!ref || quiet) return c;
  std::printf("\naccuracy against the exact reference (%llu fragments):\n",
              static_cast<unsigned long long>(ref->total()));
  std::printf("%-14s %8s %8s %10s %10s %11s %8s %9s %10s %12s %12s\n", "method", "Rh", "Rr", "exact px", "geom ovf",
              "resolve ovf", "OIT max", "OIT RMSE", "OIT PSNR", "allocated", "needed");
  for (const auto& r : c.results) {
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
    const bool oit = a.params.effect == "oit";
    char maxDiff[16], rmse[16];
    std::snprintf(maxDiff, sizeof maxDiff, "%d", acc.transparencyError.maxChannelDifference);
    std::snprintf(rmse, sizeof rmse, "%.3f", acc.transparencyError.rmse);
    char right[16];
    if (acc.listsCompared)
      std::snprintf(right, sizeof right, "%.4f", acc.rightRatio);
    else
      std::snprintf(right, sizeof right, "-");
    std::printf("%-14s %8.4f %8s %10s %10llu %11llu %8s %9s %10s %12s %12s\n", r.method.c_str(), acc.hitRatio, right,
                exact, static_cast<unsigned long long>(acc.geometryOverflow),
                static_cast<unsigned long long>(acc.resolveOverflow), oit ? maxDiff : "-", oit ? rmse : "-",
                oit ? psnr : "-", humanBytes(r.bytesHeld).c_str(), humanBytes(acc.bytesNeeded).c_str());
  }
  // --methods auto: its regret against the fixed methods of this run (issue 13).
  nlohmann::json regret;
  const std::string regretLine = strata::tools::autoRegret(c.results, req, *ref, regret);
  if (!regretLine.empty()) {
    std::printf("\n%s\n", regretLine.c_str());
    for (auto& j : c.methods)
      if (j.value("method", "") == "auto" && j.contains("auto")) j["auto"]["regret"] = regret;
  }
  // Time ratios within this run (lavapipe times are CPU times: only ratios compare).
  const MethodResult *base = nullptr, *zb = nullptr;
  for (const auto& r : c.results) {
    if (r.method == "ab_fixed" && r.supported) base = &r;
    if (r.method == "zbuffer" && r.supported) zb = &r;
  }
  if (base || zb) {
    std::printf("\ntime ratios (median total GPU ms, this run):\n");
    for (const auto& r : c.results) {
      if (!r.supported) continue;
      std::printf("%-14s", r.method.c_str());
      if (base) std::printf("  x%.2f of ab_fixed", r.totalGpuMs.median / base->totalGpuMs.median);
      if (zb) std::printf("  x%.2f of zbuffer", r.totalGpuMs.median / zb->totalGpuMs.median);
      std::printf("\n");
    }
  }
  return c;
}

// Trim / CSG / collide: every method with a trim variant against the CPU trim reference.
Configuration runTrimConfiguration(strata::gpu::Context& ctx, const strata::Scene& scene, const Args& a,
                                   const strata::tools::BenchOptions& bo) {
  using namespace strata;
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
    times.emplace_back(m, r.totalGpuMs.median);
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
    if (!a.pngDir.empty()) {
      std::filesystem::create_directories(a.pngDir);
      const auto dir = std::filesystem::path(a.pngDir);
      const std::string file = (dir / (scene.name + "_" + a.params.effect + "_" + m + ".png")).string();
      writePng(file, r.frame);
      j["png"] = file;
      if (cpu) {
        const std::string diff = (dir / (scene.name + "_" + a.params.effect + "_" + m + "_diff.png")).string();
        writePng(diff, diffImage(r.frame, cpu->image));
        j["diff_png"] = diff;
      }
    }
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

struct SweepPoint {
  std::string label;
  uint32_t width, height, counters;
  float density;                     // < 0: the scene as given
  float zoom = 1.0f;                 // camera moved towards its target by this factor
  uint32_t k = 0;                    // 0: as given
  std::string sceneKey, sceneValue;  // a built-in scene parameter to set (n, tess, order, front)
  int culling = -1;                  // peeling: -1 as given, 0 off, 1 on
};

std::vector<SweepPoint> sweepPoints(const Args& a, bool synthetic, bool peelstack) {
  const size_t colon = a.sweep.find(':');
  const std::string kind = a.sweep.substr(0, colon);
  std::vector<std::string> values;
  if (colon != std::string::npos) {
    std::stringstream ss(a.sweep.substr(colon + 1));
    for (std::string v; std::getline(ss, v, ',');)
      if (!v.empty()) values.push_back(v);
  }
  std::vector<SweepPoint> pts;
  const SweepPoint base{"", a.width, a.height, a.params.counters, -1.0f};
  if (kind == "resolution") {
    if (values.empty()) values = {"256x192", "512x384", "1024x768"};
    for (const auto& v : values) {
      const size_t x = v.find('x');
      if (x == std::string::npos) throw InputError("--sweep resolution", "expected WxH values, got '" + v + "'");
      SweepPoint p = base;
      p.width = parseCount("--sweep resolution", v.substr(0, x), 1, 65536);
      p.height = parseCount("--sweep resolution", v.substr(x + 1), 1, 65536);
      p.label = v;
      pts.push_back(p);
    }
  } else if (kind == "counters") {
    if (values.empty()) values = {"1", "2", "4", "8", "16", "30", "64", "128", "256"};
    for (const auto& v : values) {
      SweepPoint p = base;
      p.counters = parseCount("--sweep counters", v, 1, 4096);
      p.label = "S=" + v;
      pts.push_back(p);
    }
  } else if (kind == "density") {
    if (!synthetic) throw InputError("--sweep density", "needs --scene builtin:synthetic (pd is its parameter)");
    if (values.empty()) values = {"0.1", "0.25", "0.5", "0.75", "1"};
    for (const auto& v : values) {
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (*end || !(d > 0 && d <= 1)) throw InputError("--sweep density", "pd must be in (0, 1], got '" + v + "'");
      SweepPoint p = base;
      p.density = static_cast<float>(d);
      p.label = "pd=" + v;
      pts.push_back(p);
    }
  } else if (kind == "n" || kind == "tess" || kind == "order") {
    // Synthetic-scene parameters: fragments per pixel (Fig. 7.6), tessellation (Fig. 7.8),
    // arrival order.
    if (!synthetic) throw InputError("--sweep " + kind, "needs --scene builtin:synthetic");
    if (values.empty())
      values = kind == "n"      ? std::vector<std::string>{"16", "64", "256", "1024"}
               : kind == "tess" ? std::vector<std::string>{"1", "4", "16", "64"}
                                : std::vector<std::string>{"sorted", "random", "reverse"};
    for (const auto& v : values) {
      SweepPoint p = base;
      p.sceneKey = kind;
      p.sceneValue = v;
      p.label = kind + "=" + v;
      pts.push_back(p);
    }
  } else if (kind == "coplanarity") {
    // Thesis Fig. 6.4: the synthetic scene's coplanar share cp (its Cp), from none to all.
    if (!synthetic) throw InputError("--sweep coplanarity", "needs --scene builtin:synthetic (cp is its parameter)");
    if (values.empty()) values = {"0", "0.25", "0.5", "0.75", "1"};
    for (const auto& v : values) {
      char* end = nullptr;
      const double cp = std::strtod(v.c_str(), &end);
      if (v.empty() || *end || !(cp >= 0 && cp <= 1))
        throw InputError("--sweep coplanarity", "cp must be in [0, 1], got '" + v + "'");
      SweepPoint p = base;
      p.sceneKey = "cp";
      p.sceneValue = v;
      p.label = "cp=" + v;
      pts.push_back(p);
    }
  } else if (kind == "culling") {
    // Thesis Fig. 6.6: culling off and on with 0, 1, 2 objects that get completely peeled
    // (the spheres of builtin:peelstack in front of its quads).
    if (!peelstack) throw InputError("--sweep culling", "needs --scene builtin:peelstack (front is its parameter)");
    if (values.empty()) values = {"0", "1", "2"};
    for (const auto& v : values) {
      parseCount("--sweep culling", v, 0, 4);
      for (int on = 0; on < 2; ++on) {
        SweepPoint p = base;
        p.sceneKey = "front";
        p.sceneValue = v;
        p.culling = on;
        p.label = "front=" + v + (on ? ",culling" : ",no-culling");
        pts.push_back(p);
      }
    }
  } else if (kind == "k") {
    // Thesis Fig. 7.5: the k-buffers as k grows (on the synthetic scene, n = 128).
    if (values.empty()) values = {"4", "8", "16", "32", "64"};
    for (const auto& v : values) {
      SweepPoint p = base;
      p.k = parseCount("--sweep k", v, 1, 1024);
      p.label = "k=" + v;
      pts.push_back(p);
    }
  } else if (kind == "zoom") {
    // From sparse to dense (thesis Fig. 5.3): the camera closes in, the object fills and then
    // overflows the viewport, clipped at its borders.
    if (values.empty()) values = {"1", "1.5", "2", "3", "4"};
    for (const auto& v : values) {
      char* end = nullptr;
      const double z = std::strtod(v.c_str(), &end);
      if (*end || !(z >= 0.1 && z <= 100))
        throw InputError("--sweep zoom", "zoom must be in [0.1, 100], got '" + v + "'");
      SweepPoint p = base;
      p.zoom = static_cast<float>(z);
      p.label = "zoom=" + v;
      pts.push_back(p);
    }
  } else {
    throw InputError("--sweep", "unknown sweep '" + kind +
                                    "' (resolution, counters, density, zoom, k, n, tess, order, culling, coplanarity)");
  }
  return pts;
}

// "synthetic?n=64&pd=0.5" with one parameter replaced (or added).
std::string withParam(const std::string& spec, const std::string& key, const std::string& value) {
  const size_t q = spec.find('?');
  std::string out = spec.substr(0, q) + "?";
  if (q != std::string::npos) {
    std::stringstream ss(spec.substr(q + 1));
    for (std::string kv; std::getline(ss, kv, '&');)
      if (kv.rfind(key + "=", 0) != 0) out += kv + "&";
  }
  return out + key + "=" + value;
}

int run(int argc, char** argv) {
  Args a;
  try {
    a = parseArgs(argc, argv);
  } catch (const strata::UsageError&) {
    throw;
  } catch (const InputError& e) {
    throw strata::UsageError(e.source(), e.problem());  // the command line itself: exit 2
  }
  // Outputs are checked (and their folders created) before any work: an unwritable --json
  // must not cost the results of every method (issue 18).
  if (!a.json.empty()) strata::prepareOutputFile(a.json, {}, "JSON file (--json)");
  if (!a.csv.empty()) strata::prepareOutputFile(a.csv, {}, "CSV file (--csv)");
  if (!a.pngDir.empty()) strata::prepareOutputDir(a.pngDir, "PNG folder (--png)");
  if (!a.dotDir.empty()) strata::prepareOutputDir(a.dotDir, "graph folder (--dot)");
  if (!a.chartsDir.empty()) strata::prepareOutputDir(a.chartsDir, "chart folder (--charts)");
#ifndef NDEBUG
  a.validation = true;  // debug builds run with the validation layer
#endif
  strata::gpu::ContextOptions co;
  co.validation = a.validation;
  co.deviceSubstring = a.device;
  strata::gpu::Context ctx(co);
  if (a.list) return listMethods(ctx);

  const bool builtin = a.scene.rfind("builtin:", 0) == 0;
  auto loadSceneFor = [&](uint32_t w, uint32_t h, const std::string& key, const std::string& value) {
    const float aspect = static_cast<float>(w) / static_cast<float>(h);
    strata::Scene s =
        !builtin
            ? strata::loadScene(a.scene)
            : strata::builtinScene(key.empty() ? a.scene.substr(8) : withParam(a.scene.substr(8), key, value), aspect);
    if (!a.camera.empty() && a.camera[0] == '@') {  // --camera @FILE: the spec is in FILE
      std::ifstream f(a.camera.substr(1));
      std::string spec;
      if (!f || !std::getline(f, spec)) throw InputError(a.camera.substr(1), "cannot read a camera spec");
      s.camera = strata::parseCameraSpec(spec, a.camera.substr(1), s.camera);
    } else if (!a.camera.empty()) {
      s.camera = strata::parseCameraSpec(a.camera, "--camera", s.camera);
    }
    return s;
  };
  const strata::Scene scene = loadSceneFor(a.width, a.height, "", "");
  bool trimWrong = false;  // a trim variant showed an unflagged pixel unlike the CPU reference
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
  if (a.frame) {  // issue 13: the scene-driven frame against a fixed-method frame
    if (a.methods.size() > 1) throw InputError("--scene-frame", "takes one capture method or auto, not a list");
    const std::string fm = a.methods[0] == "zbuffer" ? "auto" : a.methods[0];
    const nlohmann::json fj =
        strata::tools::runFrameBench(ctx, scene, bo, fm, a.accuracyReq, a.budget, a.pngDir, a.dotDir);
    if (!a.json.empty())
      std::ofstream(a.json) << nlohmann::json{{"tool", "vkbench"}, {"device", ctx.deviceName()},
                                              {"scene", scene.name}, {"width", a.width},
                                              {"height", a.height}, {"frame", fj}}
                                   .dump(2)
                            << "\n";
    return ctx.problemCount() ? 1 : 0;
  }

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
                     {"params",
                      {{"k", a.params.k},
                       {"slots", a.params.slots},
                       {"counters", a.params.counters},
                       {"pool_per_pixel", a.params.poolPerPixel},
                       {"max_resolve", a.params.maxResolve}}}};
  std::vector<MethodResult> chartResults;
  std::vector<std::string> sweepLabels;
  std::vector<std::vector<MethodResult>> sweepResults;
  std::ofstream csv;
  if (!a.csv.empty()) {
    const auto parent = std::filesystem::path(a.csv).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    csv.open(a.csv);
    if (!csv) throw InputError(a.csv, "cannot write the CSV file");
    csv << "sweep,value,width,height,counters,k,method,supported,total_gpu_ms,min_gpu_ms,max_gpu_ms,bytes_held,bytes_"
           "needed,"
           "hit_ratio,exact_pixel_share,geometry_overflow,resolve_overflow,oit_rmse,ms_per_mib,generated_fragments,"
           "geometry_passes_run,pixels_left_at_bound,culling,culled_object_draws,scene_cp,scene_coplanar_fragments,"
           "scene_f2b_hit_ratio,right_ratio\n";
  }
  auto writeCsv = [&](const std::string& sweep, const SweepPoint& p, const Configuration& c) {
    if (!csv.is_open()) return;
    for (const auto& r : c.results) {
      const auto& acc = r.accuracy;
      csv << sweep << "," << p.label << "," << p.width << "," << p.height << "," << p.counters << ","
          << (p.k ? p.k : a.params.k) << "," << r.method << "," << (r.supported ? 1 : 0) << "," << r.totalGpuMs.median
          << "," << r.totalGpuMs.min << "," << r.totalGpuMs.max << "," << r.bytesHeld << "," << acc.bytesNeeded << ","
          << acc.hitRatio << "," << (acc.pixels ? double(acc.exactPixels) / double(acc.pixels) : 0.0) << ","
          << acc.geometryOverflow << "," << acc.resolveOverflow << "," << acc.transparencyError.rmse << ","
          << (r.bytesHeld ? r.totalGpuMs.median / (double(r.bytesHeld) / (1024.0 * 1024.0)) : 0.0) << ","
          << acc.generated << "," << r.geometryPassesRun << "," << r.pixelsLeftAtBound << ","
          << ((p.culling >= 0 ? p.culling == 1 : a.params.culling) ? 1 : 0) << "," << r.culledObjectIterations << ","
          << c.coplanarity.cp() << "," << c.coplanarity.coplanarFragments << "," << c.coplanarity.f2bHitRatio() << ","
          << (acc.listsCompared ? acc.rightRatio : -1.0) << "\n";
    }
  };

  if (isTrimEffect(a.params.effect)) {
    if (!a.sweep.empty()) throw InputError("--sweep", "not with the trim effects (one configuration per run)");
    Configuration c = runTrimConfiguration(ctx, scene, a, bo);
    out["methods"] = c.methods;
    if (!c.reference.is_null()) out["reference"] = c.reference;
    for (const auto& m : c.methods)
      if (m.contains("trim_accuracy") && m["trim_accuracy"]["wrong_pixels"].is_number() &&
          m["trim_accuracy"]["wrong_pixels"].get<uint64_t>() > 0)
        trimWrong = true;
  } else if (a.sweep.empty()) {
    Configuration c = runConfiguration(ctx, scene, a, bo, false);
    out["methods"] = c.methods;
    if (!c.reference.is_null()) out["reference"] = c.reference;
    writeCsv("none", SweepPoint{"-", a.width, a.height, a.params.counters, -1.0f}, c);
    chartResults = c.results;
  } else {
    const std::vector<SweepPoint> pts =
        sweepPoints(a, builtin && scene.name == "synthetic", builtin && scene.name == "peelstack");
    nlohmann::json sweep = nlohmann::json::array();
    for (size_t i = 0; i < pts.size(); ++i) {
      const SweepPoint& p = pts[i];
      std::fprintf(stderr, "[%zu/%zu] %s ...\n", i + 1, pts.size(), p.label.c_str());
      strata::tools::BenchOptions pbo = bo;
      pbo.width = p.width;
      pbo.height = p.height;
      pbo.params.counters = p.counters;
      if (p.k) pbo.params.k = p.k;
      if (p.culling >= 0) pbo.params.culling = p.culling == 1;
      strata::Scene ps = p.density > 0 ? loadSceneFor(p.width, p.height, "pd", std::to_string(p.density))
                                       : loadSceneFor(p.width, p.height, p.sceneKey, p.sceneValue);
      if (p.zoom != 1.0f) {
        ps.camera.eye = ps.camera.target + (ps.camera.eye - ps.camera.target) / p.zoom;
        ps.camera.nearPlane = std::min(ps.camera.nearPlane, 0.05f);
      }
      const Configuration c = runConfiguration(ctx, ps, a, pbo, true);
      std::printf("%-12s", p.label.c_str());
      for (const auto& r : c.results)
        if (r.supported)
          std::printf("  %s %.2f ms%s", r.method.c_str(), r.totalGpuMs.median,
                      r.pixelsLeftAtBound ? " (reached --max-passes)" : "");
        else
          std::printf("  %s skipped", r.method.c_str());
      if (a.accuracy) std::printf("  (scene Cp %.3f, Rh of f2b %.3f)", c.coplanarity.cp(), c.coplanarity.f2bHitRatio());
      std::printf("\n");
      sweep.push_back({{"point", p.label},
                       {"width", p.width},
                       {"height", p.height},
                       {"counters", p.counters},
                       {"density", p.density > 0 ? nlohmann::json(p.density) : nlohmann::json(nullptr)},
                       {"reference", c.reference},
                       {"methods", c.methods}});
      writeCsv(a.sweep.substr(0, a.sweep.find(':')), p, c);
      chartResults = c.results;
      sweepLabels.push_back(p.label);
      sweepResults.push_back(c.results);
    }
    out["sweep"] = sweep;
  }
  if (!a.chartsDir.empty() && a.accuracy) {
    std::filesystem::create_directories(a.chartsDir);
    const auto dir = std::filesystem::path(a.chartsDir);
    std::ofstream(dir / (scene.name + "_accuracy_time.svg"))
        << strata::tools::accuracyTimeChart(chartResults, "accuracy against time: " + scene.name);
    std::ofstream(dir / (scene.name + "_memory.svg"))
        << strata::tools::memoryChart(chartResults, "memory allocated and needed: " + scene.name);
    if (!sweepResults.empty()) {
      const std::string kind = a.sweep.substr(0, a.sweep.find(':'));
      std::ofstream(dir / (scene.name + "_sweep_" + kind + "_time.svg"))
          << strata::tools::sweepChart(sweepLabels, sweepResults, strata::tools::SweepMetric::TimeMs,
                                       "time over the " + kind + " sweep: " + scene.name);
      std::ofstream(dir / (scene.name + "_sweep_" + kind + "_memory.svg"))
          << strata::tools::sweepChart(sweepLabels, sweepResults, strata::tools::SweepMetric::MemoryMiB,
                                       "memory over the " + kind + " sweep: " + scene.name);
    }
    std::printf("charts -> %s\n", a.chartsDir.c_str());
  }
  if (csv.is_open()) std::printf("rows -> %s\n", a.csv.c_str());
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
  // A method that did not fit is a failed request: the others ran and were reported, but the
  // run as a whole says so and exits non-zero.
  // Under --sweep the methods are per sweep point: a method that did not fit at any point
  // fails the run too (issue 18: it used to exit 0).
  std::string unfit;
  const auto collectUnfit = [&](const nlohmann::json& methods, const std::string& at) {
    for (const auto& m : methods)
      if (m.contains("skip_reason") && m["skip_reason"].get<std::string>().rfind("does not fit", 0) == 0)
        unfit += (unfit.empty() ? "" : "; ") + m["method"].get<std::string>() + at + " " +
                 m["skip_reason"].get<std::string>();
  };
  if (out.contains("methods")) collectUnfit(out["methods"], "");
  if (out.contains("sweep"))
    for (const auto& p : out["sweep"])
      collectUnfit(p["methods"], " (sweep point " + p["point"].get<std::string>() + ")");
  if (!unfit.empty()) {
    std::fprintf(stderr, "vkbench: error: %s\n", unfit.c_str());
    return 1;
  }
  if (trimWrong) {
    std::fprintf(stderr, "vkbench: error: a trim variant differs from the CPU trim reference on unflagged pixels\n");
    return 1;
  }
  return a.validation && ctx.problemCount() ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Exit codes (README "Exit codes"): 0 ok, 1 input or capacity problem, 2 usage, 3 a bug.
  try {
    return run(argc, argv);
  } catch (const strata::UsageError& e) {
    std::fprintf(stderr, "vkbench: error: %s\n", e.what());
    return 2;
  } catch (const strata::Error& e) {
    std::fprintf(stderr, "vkbench: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vkbench: internal error: %s\n", e.what());
    return 3;
  }
}
